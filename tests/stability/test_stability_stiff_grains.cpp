// Stiff grains at high pressure: E_p = 100 MPa grains jammed in the membrane at 2 x 90 kPa
// (experiments/validation/membrane_jamming.toml, 40 grains). The contacts are the stiffest of the
// paper's range and the pressure twice its value: the hardest case for the time step.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "tests/cli.hpp"
#include "tests/common.hpp"
#include "tests/stability/stability_checks.hpp"

using namespace granbeam;
using namespace granbeam::test_support;

namespace {

constexpr double kDp = 1.8e5, kRamp = 5.0e-3, kE = 1.0e8;
const std::vector<std::string> kStiff = {"materials.grain.youngs_modulus=1.0e8",
                                         "membrane.pressure.dp_target=1.8e5", "run.duration=0.01"};

double total_kinetic_energy(const Simulation& sim) {
  const MembraneState& m = sim.state().membrane;
  double ke = sim.kinetic_energy();
  for (std::size_t v = 0; v < m.size(); ++v) ke += 0.5 * m.mass[v] * norm2(m.velocity[v]);
  return ke;
}

}  // namespace

TEST(Stability, StiffGrainsAt180kPa_EnergyBelowWorkDoneOverlapsShallowAndGrainsInside) {
  Scene s = load_validation("membrane_jamming.toml", kStiff);
  Simulation& sim = start(s);
  State& st = sim.state();
  const MembraneState& m = st.membrane;
  // Energy balance: kinetic + elastic energy can only come from the work of the pressure
  // (dp dV, the membrane's enclosed volume shrinking) and of the servo mold planes (-F_wall .
  // v_wall, summed step by step); contacts, springs and background damping only dissipate.
  const double e0 = total_kinetic_energy(sim) + sim.potential_energy();
  double work = 0.0, max_excess = -1.0;
  double volume = enclosed_volume(m.position, m.triangles);
  double max_overlap = 0.0, max_membrane = 0.0, winding = 1.0, r_mean = 0.0;
  for (double r : st.particles.radius) r_mean += r / static_cast<double>(st.particles.size());
  const long steps = static_cast<long>(std::ceil(s.run.duration / st.dt));
  for (long k = 1; k <= steps; ++k) {
    const double t_mid = st.time + 0.5 * st.dt;
    sim.step();
    const double v_now = enclosed_volume(m.position, m.triangles);
    work += kDp * std::min(1.0, t_mid / kRamp) * (volume - v_now);
    volume = v_now;
    for (const PlaneState& pl : st.planes) work -= dot(pl.force, pl.velocity) * st.dt;
    const double ke = total_kinetic_energy(sim);
    // Relative to the work done so far; the tolerance is the O(dt) quadrature of the work sum
    // against the integrator's exact energy exchange, below 1e-3 of it at this step size.
    if (work > 0.0) max_excess = std::max(max_excess, (ke + sim.potential_energy() - e0) / work);
    if (k % 200) continue;
    max_overlap =
        std::max(max_overlap, max_grain_overlap(st.particles.position, st.particles.radius));
    max_membrane = std::max(
        max_membrane,
        max_membrane_overlap(st.particles.position, st.particles.radius, m.position, m.triangles));
    winding = std::min(winding, min_winding(st.particles.position, m.position, m.triangles));
  }
  EXPECT_FALSE(find_unstable(st, 100.0).has_value());
  expect_dt_within_limits(st, sim.stability_limits());
  EXPECT_GT(work, 0.0);
  EXPECT_LT(max_excess, 1.0 + 1e-3) << "max (E - E0) / work = " << max_excess;
  EXPECT_GT(winding, 0.5);  // no grain left the membrane
  // Grain pairs: the mean-field Hertz overlap at dp (about 6% of R here), times 5^{2/3} ~ 2.9
  // for the strongest force chains (forces up to 5 times the mean in a jammed packing); grains on
  // the membrane carry only their own patch of the pressure (factor 2: 2^{2/3} ~ 1.6) on the
  // softer membrane contact (E* of grain and membrane material, near its E = 10 MPa).
  const double xi = hertz_pressure_overlap(kDp, r_mean, kE);
  EXPECT_GT(max_overlap, 0.3 * xi);  // the packing carries the pressure
  EXPECT_LT(max_overlap, 2.9 * xi) << "estimate " << xi;
  const double xi_m = hertz_membrane_overlap(kDp, r_mean, kE, 1.0e7, 0.49);
  EXPECT_LT(max_membrane, 1.6 * xi_m) << "estimate " << xi_m;
}

TEST(Stability, RestartInTheMiddleOfTheStiffHighPressureCase_GivesTheSameBits) {
  const auto tmp = scratch("granbeam_stability_stiff");
  std::filesystem::create_directories(tmp);
  std::string cfg = " --config " + validation_scene("membrane_jamming.toml");
  for (const auto& kv : kStiff) cfg += " --set " + kv;
  cfg += " --set run.duration=6e-3";  // the ramp ends at 5e-3 s
  const std::string full = (tmp / "full.h5").string(), part = (tmp / "part.h5").string(),
                    cont = (tmp / "cont.h5").string();
  // Stopped in the middle of the pressure ramp, with contacts loaded and sliding.
  ASSERT_EQ(run_command(exe("granbeam-run") + cfg + " --out " + full).code, 0);
  ASSERT_EQ(run_command(exe("granbeam-run") + cfg + " --out " + part + " --until 3.1e-3").code, 0);
  ASSERT_EQ(run_command(exe("granbeam-run") + " --resume " + part + " --out " + cont).code, 0);
  const LoadedCheckpoint a = read_checkpoint(full), b = read_checkpoint(cont);
  EXPECT_GT(read_checkpoint(part).state.step, 0);
  EXPECT_EQ(state_difference(a.state, b.state), "");
  std::filesystem::remove_all(tmp);
}
