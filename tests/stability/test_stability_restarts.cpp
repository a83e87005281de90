// Restart in the middle of the hard cases of test_stability_hard_cases.cpp that have none there:
// 5 m/s impacts on a plane, a rod and the membrane, stopped while the contact is loaded (spring
// history on walls and membrane), and the largest automatic dt run. `--until` then `--resume`
// must give the bits of the uninterrupted run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/cli.hpp"
#include "tests/common.hpp"

namespace fs = std::filesystem;
using namespace granbeam;
using namespace granbeam::test_support;

namespace {

struct Restart {
  std::string difference = "a run failed";  // first differing quantity, "" for the same bits
  State stopped;                            // the state at --until
};

// Runs `config` (with `sets`) once through and once stopped at `until` and resumed.
Restart restart(const std::string& name, const std::string& config,
                const std::vector<std::string>& sets, double until) {
  const fs::path tmp = scratch("stability_restart_" + name);
  fs::create_directories(tmp);
  std::string cfg = " --config " + config;
  for (const auto& kv : sets) cfg += " --set " + kv;
  const std::string full = (tmp / "full.h5").string(), part = (tmp / "part.h5").string(),
                    cont = (tmp / "cont.h5").string();
  const CommandResult a = run_command(exe("granbeam-run") + cfg + " --out " + full);
  const CommandResult b = run_command(exe("granbeam-run") + cfg + " --out " + part + " --until " +
                                      fmt::format("{:.17g}", until));
  const CommandResult c = run_command(exe("granbeam-run") + " --resume " + part + " --out " + cont);
  EXPECT_EQ(a.code, 0) << a.output;
  EXPECT_EQ(b.code, 0) << b.output;
  EXPECT_EQ(c.code, 0) << c.output;
  Restart out;
  if (a.code || b.code || c.code) return out;
  const LoadedCheckpoint f = read_checkpoint(full), p = read_checkpoint(part),
                         r = read_checkpoint(cont);
  EXPECT_GT(p.state.step, 0);
  EXPECT_LT(p.state.step, f.state.step);
  fs::remove_all(tmp);
  out.difference = state_difference(f.state, r.state);
  out.stopped = p.state;
  return out;
}

}  // namespace

TEST(Stability, RestartInTheMiddleOfThe5msObliqueImpactOnAPlane_GivesTheSameBits) {
  // 5 m/s at 37 degrees from the normal: the plane's tangential spring is loaded at 5e-5 s
  // (the contact lasts about 1.4e-4 s).
  const Restart r = restart("plane", validation_scene("oblique_impact.toml"),
                            {"'particles.0.velocity=[3.0, 0.0, -4.0]'", "run.duration=3e-4"}, 5e-5);
  EXPECT_EQ(r.difference, "");
  ASSERT_EQ(r.stopped.plane_history.size(), 1u);
  EXPECT_EQ(r.stopped.plane_history[0].size(), 1u);  // stopped with the spring loaded
}

TEST(Stability, RestartInTheMiddleOfThe5msImpactOnARod_GivesTheSameBits) {
  const fs::path scene = scratch("stability_rod.toml");
  std::ofstream(scene) << R"(
[run]
duration = 3.0e-4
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
velocity = [3.0, 0.0, -4.0]
radius = 2.5e-3
material = "grain"
)";
  const Restart r = restart("rod", scene.string(), {}, 5e-5);
  EXPECT_EQ(r.difference, "");
  ASSERT_EQ(r.stopped.cylinder_history.size(), 1u);
  EXPECT_EQ(r.stopped.cylinder_history[0].size(), 1u);  // stopped with the spring loaded
  fs::remove(scene);
}

TEST(Stability, RestartInTheMiddleOfThe5msImpactOnTheMembrane_GivesTheSameBits) {
  // One grain fired at 5 m/s from x ~ 0.018 m at the +x face (x = 0.024 m) of the free,
  // unpressurised membrane: in contact from about 0.9e-3 s, stopped at 1.2e-3 s.
  const Restart r = restart("membrane", validation_scene("membrane_jamming.toml"),
                            {"particles.0.random.count=1", "membrane.pressure.dp_target=0.0",
                             "'particles.0.random.box_min=[0.0166, -0.0013, -0.0013]'",
                             "'particles.0.random.box_max=[0.0194, 0.0013, 0.0013]'",
                             "'particles.0.random.velocity=[5.0, 0.0, 0.0]'", "run.duration=3e-3"},
                            1.2e-3);
  EXPECT_EQ(r.difference, "");
  EXPECT_GE(r.stopped.membrane.contact_spring.size(), 1u);  // stopped in contact
}

TEST(Stability, RestartInTheMiddleOfTheLargestAutomaticDtRun_GivesTheSameBits) {
  // dt_factor = dt_limit_factor, frictional grains settling on the floor in the tube.
  const Restart r =
      restart("largest_dt", validation_scene("settling_column.toml"),
              {"run.dt_factor=0.1", "run.duration=0.02", "effects.radius_growth.rate=0.0"}, 0.0101);
  EXPECT_EQ(r.difference, "");
  EXPECT_GT(r.stopped.pair_history.size(), 0u);  // stopped with loaded grain contacts
}
