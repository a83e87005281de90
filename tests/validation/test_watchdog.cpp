// The watchdog (sim/core/watchdog.*): an unstable run stops and leaves its last good state.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "sim/core/vec3.hpp"
#include "sim/io/checkpoint.hpp"
#include "tests/cli.hpp"
#include "tests/common.hpp"
#include "tests/validation/output_files.hpp"

using namespace granbeam;
using namespace granbeam::test_support;
namespace fs = std::filesystem;

TEST(Watchdog, UnstableRun_StopsWithMessageNamingParticleAndWritesLastGoodState) {
  const fs::path out = tmp_dir() / "unstable.h5";
  const fs::path pm = tmp_dir() / "unstable.postmortem.h5";
  fs::remove(out);
  fs::remove(pm);
  // dt = 5e-5 s is twice the Rayleigh time of the smallest grain: the explicit scheme blows up.
  auto r = run_command(exe("granbeam-run") + " --config " +
                       validation_scene("settling_column.toml") + " --out " + out.string() +
                       " --set run.dt=5e-5 --set run.dt_override=true --set run.duration=1e-1"
                       " --set run.watchdog_interval=1");
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("watchdog: particle id"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 3) << r.output;  // 2 info + 1 error
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(fs::exists(pm));
  const LoadedCheckpoint cp = read_checkpoint(pm.string());
  EXPECT_EQ(cp.meta.status, "postmortem");
  for (const Vec3& v : cp.state.particles.velocity) {
    EXPECT_TRUE(is_finite(v));
    EXPECT_LE(norm(v), 100.0);
  }
}
