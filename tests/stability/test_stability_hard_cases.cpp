// Hard corners stay numerically stable: fast impacts on planes, rods and the membrane, the
// largest automatic dt run long, soft grains under high confining pressure (deep overlaps), and
// a restart in the middle of a hard case. Each asserts no non-finite value, bounded kinetic
// energy, a bounded maximum overlap, grains inside the membrane, and dt within its limit.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "sim/core/watchdog.hpp"
#include "sim/membrane/membrane_geometry.hpp"
#include "tests/cli.hpp"
#include "tests/common.hpp"

using namespace granbeam;
using namespace granbeam::test_support;

namespace {

constexpr double kR = 2.5e-3, kE = 1.0e8, kNu = 0.245, kRho = 2000.0;

// Elastic Hertz maximum overlap of a sphere on a rigid-equivalent same-material half-space.
double hertz_max_overlap(double v, double r_eff, double m_eff, double e_star) {
  return std::pow(15.0 * m_eff * v * v / (16.0 * e_star * std::sqrt(r_eff)), 0.4);
}

struct Watch {
  double max_overlap = 0.0;  // largest (R - distance to the wall) seen
  double max_ke = 0.0;
};

void expect_sane(const Simulation& sim) {
  EXPECT_FALSE(find_unstable(sim.state(), 100.0).has_value());
  for (const auto& l : sim.stability_limits()) EXPECT_LE(sim.state().dt, l.dt_max) << l.effect;
}

}  // namespace

TEST(Stability, Impact5msOnPlane_OverlapBelowElasticHertzBound_EnergyNeverGrows) {
  Scene s = load_validation("oblique_impact.toml", {"particles.0.position=" + vec(0, 0, kR + 1e-6),
                                                    "particles.0.velocity=[0.0, 0.0, -5.0]"});
  Simulation& sim = start(s);
  const double ke0 = sim.kinetic_energy();
  Watch w;
  const auto& p = sim.state().particles;
  for (int k = 0; k < 20000 && !(p.velocity[0].z > 0 && p.position[0].z > kR); ++k) {
    sim.step();
    w.max_overlap = std::max(w.max_overlap, kR - p.position[0].z);
    w.max_ke = std::max(w.max_ke, sim.kinetic_energy());
  }
  expect_sane(sim);
  const double m = kRho * 4.0 / 3.0 * M_PI * std::pow(kR, 3);
  const double e_star = kE / (2.0 * (1.0 - kNu * kNu));
  EXPECT_GT(p.velocity[0].z, 0.0);  // rebounded
  EXPECT_LT(w.max_overlap, hertz_max_overlap(5.0, kR, m, e_star) * (1.0 + 1e-3));
  EXPECT_LT(w.max_overlap, 0.15 * kR);
  EXPECT_LE(w.max_ke, ke0 * (1.0 + 1e-9));
}

TEST(Stability, Impact5msOnRod_StaysFiniteAndRebounds) {
  Scene s = scene_from(R"(
[run]
duration = 1.0e-3
[materials.grain]
[effects.contacts]
[[walls.cylinder]]
point = [-0.05, 0.0, 0.0]
axis = [1.0, 0.0, 0.0]
radius = 5.0e-3
length = 0.1
material = "grain"
[[particles]]
position = [0.0, 0.0, 0.0075011]
velocity = [0.0, 0.0, -5.0]
radius = 2.5e-3
material = "grain"
)");
  Simulation& sim = start(s);
  const double ke0 = sim.kinetic_energy();
  double max_ke = 0.0, min_gap = 1.0;
  const auto& p = sim.state().particles;
  for (int k = 0; k < 20000; ++k) {
    sim.step();
    max_ke = std::max(max_ke, sim.kinetic_energy());
    min_gap = std::min(min_gap, norm(Vec3{0, p.position[0].y, p.position[0].z}) - 7.5e-3);
  }
  expect_sane(sim);
  EXPECT_GT(p.velocity[0].z, 0.0);
  EXPECT_GT(min_gap, -0.15 * kR);
  EXPECT_LE(max_ke, ke0 * (1.0 + 1e-9));
}

TEST(Stability, Impact5msOnMembrane_GrainStaysInsideAndEnergyIsBounded) {
  // One grain fired at 5 m/s at the +x face of a free, unpressurised membrane.
  Scene s = load_validation(
      "membrane_jamming.toml",
      {"particles.0.random.count=1", "membrane.pressure.dp_target=0.0", "run.duration=4e-3"});
  Simulation& sim = start(s);
  State& st = sim.state();
  st.particles.position[0] = {0.018, 0.0, 0.0};
  st.particles.velocity[0] = {5.0, 0.0, 0.0};
  const double ke0 = sim.kinetic_energy();
  double max_ke = 0.0, min_winding = 1.0;
  const long steps = static_cast<long>(s.run.duration / st.dt);
  for (long k = 0; k < steps; ++k) {
    sim.step();
    if (k % 20 == 0) {
      min_winding = std::min(
          min_winding,
          winding_number(st.membrane.position, st.membrane.triangles, st.particles.position[0]));
      double ke = sim.kinetic_energy();
      for (std::size_t v = 0; v < st.membrane.size(); ++v)
        ke += 0.5 * st.membrane.mass[v] * norm2(st.membrane.velocity[v]);
      max_ke = std::max(max_ke, ke);
    }
  }
  expect_sane(sim);
  EXPECT_GT(min_winding, 0.999);  // the grain never left the membrane
  EXPECT_LE(max_ke, ke0 * (1.0 + 1e-6));
  EXPECT_LT(st.particles.velocity[0].x, 5.0);  // the membrane caught it
}

TEST(Stability, LargestAutomaticDt_LongRun_StaysBoundedWithShallowOverlaps) {
  // dt_factor = dt_limit_factor: the largest step the selector allows, for 20000 steps of
  // frictional grains settling under gravity (growth switched off).
  Scene s = load_validation("settling_column.toml", {"run.dt_factor=0.1", "run.duration=1.0",
                                                     "effects.radius_growth.rate=0.0"});
  Simulation& sim = start(s);
  const ParticleArrays& p = sim.state().particles;
  double e_in = sim.kinetic_energy();
  for (std::size_t i = 0; i < p.size(); ++i) e_in += p.mass[i] * 9.81 * (p.position[i].z + 0.1);
  double max_ke = 0.0, max_rel_overlap = 0.0;
  for (int k = 1; k <= 20000; ++k) {
    sim.step();
    if (k % 500) continue;
    max_ke = std::max(max_ke, sim.kinetic_energy());
    for (std::size_t i = 0; i < p.size(); ++i)
      max_rel_overlap = std::max(max_rel_overlap, -p.position[i].z / p.radius[i] + 1.0);
  }
  expect_sane(sim);
  EXPECT_LT(max_ke, e_in);           // no more than the energy put in (kinetic + gravity)
  EXPECT_LT(max_rel_overlap, 0.05);  // floor overlaps stay below 5% of a radius
}

TEST(Stability, SoftGrainsAt120kPa_DeepOverlapsStayBoundedAndInside) {
  // E_p = 5 MPa grains under 120 kPa: overlaps are deep but bounded, nothing leaks.
  Scene s = load_validation("membrane_jamming.toml",
                            {"materials.grain.youngs_modulus=5.0e6",
                             "membrane.pressure.dp_target=1.2e5", "run.duration=0.01"});
  Simulation& sim = start(s);
  State& st = sim.state();
  const long steps = static_cast<long>(s.run.duration / st.dt);
  double max_rel = 0.0, r_mean = 0.0;
  for (double r : st.particles.radius) r_mean += r / static_cast<double>(st.particles.size());
  // Mean-field estimate: a contact carries about dp (2R)^2; Hertz then gives the overlap.
  const double e_star = 5.0e6 / (2.0 * (1.0 - kNu * kNu));
  const double f_contact = 1.2e5 * 4.0 * r_mean * r_mean;
  const double xi_estimate =
      std::pow(f_contact / (4.0 / 3.0 * e_star * std::sqrt(0.5 * r_mean)), 2.0 / 3.0) / r_mean;
  for (long k = 0; k < steps; ++k) sim.step();
  for (std::size_t i = 0; i < st.particles.size(); ++i) {
    EXPECT_GT(winding_number(st.membrane.position, st.membrane.triangles, st.particles.position[i]),
              0.999);
    for (std::size_t j = i + 1; j < st.particles.size(); ++j) {
      const double xi = st.particles.radius[i] + st.particles.radius[j] -
                        norm(st.particles.position[i] - st.particles.position[j]);
      max_rel = std::max(max_rel, xi / std::min(st.particles.radius[i], st.particles.radius[j]));
    }
  }
  expect_sane(sim);
  EXPECT_GT(xi_estimate, 0.2);            // deep overlaps are this regime's physics
  EXPECT_GT(max_rel, 0.5 * xi_estimate);  // the packing carries the pressure
  EXPECT_LT(max_rel, 1.6 * xi_estimate);  // and no contact runs away beyond the estimate
  EXPECT_LT(max_rel, 0.6);
}

TEST(Stability, RestartInTheMiddleOfTheSoftHighPressureCase_GivesTheSameBits) {
  const auto tmp = granbeam::test_support::scratch("granbeam_stability");
  std::filesystem::create_directories(tmp);
  const std::string cfg =
      " --config " + validation_scene("membrane_jamming.toml") +
      " --set materials.grain.youngs_modulus=5.0e6 --set membrane.pressure.dp_target=1.2e5"
      " --set run.duration=4e-3";
  const std::string full = (tmp / "full.h5").string(), part = (tmp / "part.h5").string(),
                    cont = (tmp / "cont.h5").string();
  ASSERT_EQ(run_command(exe("granbeam-run") + cfg + " --out " + full).code, 0);
  ASSERT_EQ(run_command(exe("granbeam-run") + cfg + " --out " + part + " --until 2.1e-3").code, 0);
  ASSERT_EQ(run_command(exe("granbeam-run") + " --resume " + part + " --out " + cont).code, 0);
  EXPECT_EQ(state_difference(read_checkpoint(full).state, read_checkpoint(cont).state), "");
}
