// A user dt above the limit and a deliberately unstable run, with a membrane: the hard case the
// validation suite (tests/validation, grains only) does not cover. The membrane's edge springs
// limit dt below the contacts here (membrane_jamming.toml: 0.2/omega_max = 7.8e-7 s against
// 0.1 T_R = 2.4e-6 s), and a blown-up spring net must not pass for a good state.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <regex>

#include "tests/cli.hpp"
#include "tests/common.hpp"
#include "tests/stability/stability_checks.hpp"

namespace fs = std::filesystem;
using namespace granbeam;
using namespace granbeam::test_support;

namespace {

double limit_of(const Simulation& sim, const std::string& effect) {
  for (const auto& l : sim.stability_limits())
    if (l.effect == effect) return l.dt_max;
  ADD_FAILURE() << "no limit of " << effect;
  return 0.0;
}

}  // namespace

TEST(Stability, UserDtAboveMembraneSpringLimit_IsRefusedNamingMembraneSprings) {
  // 1e-6 s: below every contact limit, above the edge springs' one, so only they can refuse it.
  Scene s = load_validation("membrane_jamming.toml");
  Simulation& sim = start(s);
  const double dt = 1.0e-6;
  ASSERT_GT(limit_of(sim, "contacts"), dt);
  ASSERT_GT(limit_of(sim, "membrane_contacts"), dt);
  ASSERT_LT(limit_of(sim, "membrane_springs"), dt);
  const fs::path out = scratch("stability_refused.h5");
  fs::remove(out);
  const CommandResult r =
      run_command(exe("granbeam-run") + " --config " + validation_scene("membrane_jamming.toml") +
                  " --out " + out.string() + " --set run.dt=1e-6");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("exceeds the stability limit"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("effect 'membrane_springs'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("omega_max"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;  // one line
  EXPECT_FALSE(fs::exists(out));
}

TEST(Stability, UnstableMembraneRun_WatchdogStopsNamingTheVertexAndQuantity_NoGarbageWritten) {
  // dt = 1e-5 s with the override: 13 times the edge springs' limit (omega_max dt = 2.5 > 2,
  // beyond velocity Verlet's stability bound), still below the grains' Rayleigh time.
  const fs::path dir = scratch("stability_unstable");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "unstable.h5", pm = dir / "unstable.postmortem.h5";
  const CommandResult r =
      run_command(exe("granbeam-run") + " --config " + validation_scene("membrane_jamming.toml") +
                  " --out " + out.string() +
                  " --set run.dt=1e-5 --set run.dt_override=true --set run.duration=2e-3"
                  " --set run.watchdog_interval=1 --set run.output_interval=1e-4");
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_TRUE(std::regex_search(
      r.output, std::regex("watchdog: membrane vertex [0-9]+ (moves at [0-9.e+]+ m/s > "
                           "run.max_speed|has a non-finite (position|velocity|force))")))
      << r.output;
  EXPECT_NE(r.output.find("postmortem.h5"), std::string::npos) << r.output;
  // No regular output, no left-over temporary: only the post-mortem file and its sidecar.
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_NE(e.path().filename().string().find("postmortem"), std::string::npos) << e.path();
  ASSERT_TRUE(fs::exists(pm));
  const LoadedCheckpoint cp = read_checkpoint(pm.string());
  EXPECT_EQ(cp.meta.status, "postmortem");
  // The checkpoint holds the last state the watchdog passed: finite and below run.max_speed,
  // membrane included (before the watchdog checked vertices, it held 1e148 m/s vertices).
  EXPECT_FALSE(find_unstable(cp.state, 100.0).has_value());
  EXPECT_GT(cp.state.step, 0);
  fs::remove_all(dir);
}
