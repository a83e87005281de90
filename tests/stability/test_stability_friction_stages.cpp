// The friction extremes through the stage executables: mu = 0 and mu = 1.2 during jamming and
// bending (experiments/stability/beam_mu0.toml, beam_mu1_2.toml: 141 grains, one frictionless
// packing shared by all cases), and mu = 0.3 at the largest dt the stages allow
// (beam_largest_dt.toml). The outputs are made once per build of the stages and read back with
// the sim/io readers: every frame must be finite, energetically bounded, with shallow overlaps
// and every grain inside the membrane, at the automatic dt.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>

#include <fmt/format.h>

#include "tests/cli.hpp"
#include "tests/common.hpp"
#include "tests/stability/stability_checks.hpp"

namespace fs = std::filesystem;
using namespace granbeam;
using namespace granbeam::test_support;

namespace {

// Both configs: E_p = 100 MPa, dp_target = 90 kPa, rods at 0.1 m/s (speed-up 500).
constexpr double kE = 1.0e8, kDp = 9.0e4, kRodSpeed = 2.0e-4 * 500.0;
// The stages' membrane material (docs/beam-format.md, [membrane] defaults).
constexpr double kEm = 1.0e7, kNuM = 1.0 / 3.0;

const std::vector<std::string> kCases = {"mu0", "mu1_2", "largest_dt"};

std::string config(const std::string& c) {
  return std::string(GRANBEAM_SOURCE_DIR) + "/experiments/stability/beam_" + c + ".toml";
}

double friction(const std::string& c) {
  return c == "mu0" ? 0.0 : c == "mu1_2" ? 1.2 : 0.3;
}

std::string stage_cmd(const std::string& stage, const std::string& args) {
  return "OMP_NUM_THREADS=1 " + exe("granbeam-" + stage) + " --log-level warn " + args;
}

// packing.h5 (shared), jam_<case>.h5 and bend_<case>.h5, made once per build of the stages.
const fs::path& outputs() {
  static const fs::path dir = [] {
    std::uint64_t stamp = 0;  // changes with any input
    std::vector<std::string> inputs = {exe("granbeam-prepare"), exe("granbeam-jam"),
                                       exe("granbeam-bend")};
    for (const auto& c : kCases) inputs.push_back(config(c));
    for (const auto& f : inputs)
      stamp = stamp * 31 +
              static_cast<std::uint64_t>(fs::last_write_time(f).time_since_epoch().count());
    const fs::path d = fs::path(GRANBEAM_BIN_DIR) / ("stability_stages_" + std::to_string(stamp));
    if (fs::exists(d / "bend_largest_dt.h5")) {
      test_support::remove_other_build_caches(d, "stability_stages_");
      return d;
    }
    const fs::path tmp = d.string() + ".tmp" + std::to_string(::getpid());
    fs::create_directories(tmp);
    auto run = [&](const std::string& stage, const std::string& args) {
      const CommandResult r = run_command(stage_cmd(stage, args));
      if (r.code != 0) throw std::runtime_error(stage + " failed: " + r.output);
    };
    const std::string pack = (tmp / "packing.h5").string();
    run("prepare", "--config " + config("mu0") + " --out " + pack);
    for (const std::string& mu : kCases) {
      const std::string jam = (tmp / ("jam_" + mu + ".h5")).string();
      run("jam", "--config " + config(mu) + " --in " + pack + " --out " + jam);
      run("bend", "--config " + config(mu) + " --in " + jam + " --out " +
                      (tmp / ("bend_" + mu + ".h5")).string());
    }
    std::error_code ec;
    fs::rename(tmp, d, ec);  // another test process may have won the race: use its outputs
    if (ec) fs::remove_all(tmp);
    test_support::remove_other_build_caches(d, "stability_stages_");
    return d;
  }();
  return dir;
}

std::string output(const std::string& stage, const std::string& mu) {
  return (outputs() / (stage + "_" + mu + ".h5")).string();
}

struct Measured {
  double grain_overlap = 0.0, membrane_overlap = 0.0, winding = 1.0, max_ke = 0.0;
  double r_mean = 0.0;
};

// Every frame: finite, grains inside, overlaps; the final checkpoint: sane and dt within limits.
Measured check_common(const std::string& file, double mu) {
  Measured out;
  const Frames fr = read_frames(file);
  EXPECT_GT(fr.count, 10u);
  EXPECT_GT(fr.vertices, 0u);
  for (const auto* v :
       {&fr.position, &fr.velocity, &fr.angular_velocity, &fr.radius, &fr.membrane_position,
        &fr.membrane_velocity, &fr.grain_ke, &fr.membrane_ke})
    EXPECT_TRUE(all_finite(*v));
  for (std::size_t f = 0; f < fr.count; ++f) {
    const auto x = fr.grains_at(f), v = fr.membrane_at(f);
    const auto r = fr.radii_at(f);
    out.grain_overlap = std::max(out.grain_overlap, max_grain_overlap(x, r));
    out.membrane_overlap =
        std::max(out.membrane_overlap, max_membrane_overlap(x, r, v, fr.triangles));
    out.winding = std::min(out.winding, min_winding(x, v, fr.triangles));
    out.max_ke = std::max(out.max_ke, fr.grain_ke[f] + fr.membrane_ke[f]);
  }
  for (double r : fr.radii_at(0)) out.r_mean += r / static_cast<double>(fr.grains);
  const LoadedCheckpoint cp = read_checkpoint(file);
  EXPECT_FALSE(find_unstable(cp.state, 100.0).has_value());
  const Scene scene = stored_scene(cp);
  expect_dt_within_limits(cp.state, scene.simulation->stability_limits());
  const int g = scene.materials.index_of("grain");
  EXPECT_EQ(scene.materials.pair(g, g).friction, mu);  // the case it claims to be
  // Grain pairs hold tangential springs only with friction (the membrane keeps its mu_m = 1.2).
  if (mu == 0.0)
    EXPECT_EQ(cp.state.pair_history.size(), 0u);
  else
    EXPECT_GT(cp.state.pair_history.size(), 0u);
  EXPECT_GT(out.winding, 0.5);  // no grain left the membrane in any frame
  return out;
}

// Grain pairs: the mean-field Hertz overlap at dp, times 5^{2/3} ~ 2.9 for the strongest force
// chains (forces up to 5 times the mean in a jammed packing). Grains on the membrane carry their
// own patch of the pressure (factor 2 for the spread of patch sizes: 2^{2/3} ~ 1.6) on the softer
// grain-membrane contact.
void expect_shallow_overlaps(const Measured& m) {
  const double xi = hertz_pressure_overlap(kDp, m.r_mean, kE);
  const double xi_m = hertz_membrane_overlap(kDp, m.r_mean, kE, kEm, kNuM);
  EXPECT_LT(m.grain_overlap, 2.9 * xi) << "mean-field estimate " << xi;
  EXPECT_LT(m.membrane_overlap, 1.6 * xi_m) << "mean-field estimate " << xi_m;
}

// Jamming: the kinetic energy (grains and membrane) never exceeds the initial one plus the work
// of the pressure, at most dp_target (V_0 - V_min) for an enclosed volume shrinking from V_0 to
// V_min (the mold servos add loads of dp/100 per face: 1% more).
void check_jam(const std::string& mu) {
  const std::string file = output("jam", mu);
  const Measured m = check_common(file, friction(mu));
  const auto volume = observable(file, "membrane/enclosed_volume");
  const double v_min = *std::min_element(volume.begin(), volume.end());
  const double work = 1.01 * kDp * (volume.front() - v_min);
  const auto ke = observable(file, "kinetic_energy"),
             ke_m = observable(file, "membrane/kinetic_energy");
  EXPECT_GT(work, 0.0);
  EXPECT_LT(m.max_ke, ke.front() + ke_m.front() + work);
  // The packing carries the pressure: the deepest contact is at least a third of the estimate.
  EXPECT_GT(m.grain_overlap, hertz_pressure_overlap(kDp, m.r_mean, kE) / 3.0);
  expect_shallow_overlaps(m);
}

// Bending: the kinetic energy never exceeds the initial one plus the work of the rods (rod force
// times rod travel, trapezoidal over the frames) and of the pressure (dp_target times the largest
// volume decrease); factor 2 for sampling the rod force only at the frames.
void check_bend(const std::string& mu) {
  const std::string file = output("bend", mu);
  const Measured m = check_common(file, friction(mu));
  const Frames fr = read_frames(file);
  const auto force = observable(file, "rod_force");
  const auto volume = observable(file, "membrane/enclosed_volume");
  double w_rod = 0.0;
  for (std::size_t k = 1; k < force.size(); ++k)
    w_rod += 0.5 * (force[k] + force[k - 1]) * kRodSpeed * (fr.time[k] - fr.time[k - 1]);
  const double w_p =
      kDp * std::max(0.0, volume.front() - *std::min_element(volume.begin(), volume.end()));
  const double ke0 = fr.grain_ke[0] + fr.membrane_ke[0];
  EXPECT_GT(w_rod, 0.0);
  EXPECT_LT(m.max_ke, ke0 + 2.0 * (std::abs(w_rod) + w_p));
  expect_shallow_overlaps(m);
}

// --until in the middle of a stage, --resume, and the same final bits as the uninterrupted run.
void check_restart(const std::string& stage, const std::string& mu, const std::string& in) {
  const LoadedCheckpoint full = read_checkpoint(output(stage, mu));
  const LoadedCheckpoint before = read_checkpoint(in);
  const double half = 0.5 * (before.state.time + full.state.time);
  const std::string base = scratch("stability_" + stage + "_" + mu).string();
  CommandResult r =
      run_command(stage_cmd(stage, "--config " + config(mu) + " --in " + in + " --out " + base +
                                       ".half.h5 --until " + fmt::format("{:.17g}", half)));
  ASSERT_EQ(r.code, 0) << r.output;
  r = run_command(stage_cmd(stage, "--resume " + base + ".half.h5 --out " + base + ".h5"));
  ASSERT_EQ(r.code, 0) << r.output;
  const LoadedCheckpoint resumed = read_checkpoint(base + ".h5");
  const std::int64_t stopped = read_checkpoint(base + ".half.h5").state.step;
  EXPECT_GT(stopped, before.state.step);
  EXPECT_LT(stopped, full.state.step);
  EXPECT_EQ(state_difference(full.state, resumed.state), "");
  for (const char* s : {".half.h5", ".half.h5.xdmf", ".h5", ".h5.xdmf"}) fs::remove(base + s);
}

}  // namespace

TEST(Stability, JamAtMu0_FramesFiniteEnergyBelowPressureWorkOverlapsShallowGrainsInside) {
  check_jam("mu0");
}

TEST(Stability, JamAtMu1_2_FramesFiniteEnergyBelowPressureWorkOverlapsShallowGrainsInside) {
  check_jam("mu1_2");
}

TEST(Stability, BendAtMu0_FramesFiniteEnergyBelowRodWorkOverlapsShallowGrainsInside) {
  check_bend("mu0");
}

TEST(Stability, BendAtMu1_2_FramesFiniteEnergyBelowRodWorkOverlapsShallowGrainsInside) {
  check_bend("mu1_2");
}

TEST(Stability, JamAndBendAtTheLargestAllowedDt_RunAtTheMembraneSpringLimitAndStayBounded) {
  // dt_factor = 0.1 makes the contacts' automatic dt their hard limit; the edge springs' own
  // limit is lower still and sets dt, with no margin (dt_auto = dt_max = 0.2/omega_max).
  for (const std::string stage : {"jam", "bend"}) {
    const LoadedCheckpoint cp = read_checkpoint(output(stage, "largest_dt"));
    const Scene scene = stored_scene(cp);
    bool found = false;
    for (const auto& l : scene.simulation->stability_limits())
      if (l.effect == "membrane_springs") {
        found = true;
        EXPECT_NEAR(cp.state.dt, l.dt_max, 1e-9 * l.dt_max) << stage;
      }
    EXPECT_TRUE(found) << stage;
  }
  check_jam("largest_dt");
  check_bend("largest_dt");
}

TEST(Stability, RestartInTheMiddleOfJamAtMu0_GivesTheSameBits) {
  check_restart("jam", "mu0", (outputs() / "packing.h5").string());
}

TEST(Stability, RestartInTheMiddleOfJamAtMu1_2_GivesTheSameBits) {
  check_restart("jam", "mu1_2", (outputs() / "packing.h5").string());
}

TEST(Stability, RestartInTheMiddleOfBendAtMu0_GivesTheSameBits) {
  check_restart("bend", "mu0", output("jam", "mu0"));
}

TEST(Stability, RestartInTheMiddleOfBendAtMu1_2_GivesTheSameBits) {
  check_restart("bend", "mu1_2", output("jam", "mu1_2"));
}

TEST(Stability, RestartInTheMiddleOfBendAtTheLargestAllowedDt_GivesTheSameBits) {
  check_restart("bend", "largest_dt", output("jam", "largest_dt"));
}
