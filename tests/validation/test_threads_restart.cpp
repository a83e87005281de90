// Exact restart: running to T in one go, or to T1 < T then --resume, gives the same bits; the
// resumed half also runs on a different thread count.
#include <gtest/gtest.h>

#include <filesystem>

#include <fmt/format.h>

#include "sim/io/checkpoint.hpp"
#include "tests/cli.hpp"
#include "tests/common.hpp"

using namespace granbeam;
using namespace granbeam::test_support;
namespace fs = std::filesystem;

TEST(Restart, EveryValidationScene_IncludingMembrane_UntilThenResume_IsBitIdenticalToOneRun) {
  const fs::path tmp = granbeam::test_support::scratch("granbeam_restart");
  fs::create_directories(tmp);
  int scenes = 0, membranes = 0;
  std::vector<fs::directory_entry> entries;
  for (const char* sub : {"experiments/validation"})
    for (const auto& e : fs::directory_iterator(fs::path(GRANBEAM_SOURCE_DIR) / sub))
      entries.push_back(e);
  for (const auto& entry : entries) {
    if (entry.path().extension() != ".toml") continue;
    const std::string name = entry.path().stem().string();
    // Duration: 600 automatic steps; split after 250 (not a multiple of the output interval).
    Scene probe = load_scene_file(entry.path().string());
    test_support::start(probe);
    const double dt = probe.simulation->state().dt;
    const std::string sets = fmt::format(
        " --set run.duration={:.17g} --set run.output_interval={:.17g}", 600 * dt, 100 * dt);
    const std::string full = (tmp / (name + "_full.h5")).string();
    const std::string part = (tmp / (name + "_part.h5")).string();
    const std::string cont = (tmp / (name + "_cont.h5")).string();
    const std::string cfg = " --config " + entry.path().string();
    auto r1 = run_command(exe("granbeam-run") + cfg + " --out " + full + sets);
    ASSERT_EQ(r1.code, 0) << r1.output;
    auto r2 = run_command(exe("granbeam-run") + cfg + " --out " + part + sets +
                          fmt::format(" --until {:.17g}", 250.5 * dt));
    ASSERT_EQ(r2.code, 0) << r2.output;
    auto r3 =
        run_command(exe("granbeam-run") + " --resume " + part + " --out " + cont + " --threads 2");
    ASSERT_EQ(r3.code, 0) << r3.output;
    const LoadedCheckpoint a = read_checkpoint(full), b = read_checkpoint(cont),
                           mid = read_checkpoint(part);
    EXPECT_EQ(mid.state.step, 251) << name;
    EXPECT_EQ(a.state.step, 600) << name;
    EXPECT_EQ(state_difference(a.state, b.state), "") << name;
    membranes += a.state.membrane.size() > 0;
    ++scenes;
  }
  EXPECT_GE(scenes, 7);
  EXPECT_GE(membranes, 1);  // membrane vertices, springs and grain-membrane history restart too
}

TEST(Restart, SigtermMidRun_WritesCheckpointAndResumeMatchesUninterruptedRun) {
  const fs::path tmp = granbeam::test_support::scratch("granbeam_signal");
  fs::create_directories(tmp);
  const std::string scene = validation_scene("elastic_gas_in_box.toml");
  const std::string full = (tmp / "full.h5").string(), out = (tmp / "run.h5").string();
  const std::string interrupted = (tmp / "run.interrupted.h5").string();
  fs::remove(out);
  fs::remove(interrupted);
  // The run takes seconds; SIGTERM arrives after 0.5 s.
  auto r = run_command("( " + exe("granbeam-run") + " --config " + scene + " --out " + out +
                       " & pid=$!; sleep 0.5; kill -TERM $pid; wait $pid )");
  ASSERT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("SIGTERM"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));  // nothing under the final name
  ASSERT_TRUE(fs::exists(interrupted));
  const LoadedCheckpoint cp = read_checkpoint(interrupted);
  EXPECT_EQ(cp.meta.status, "interrupted");
  EXPECT_GT(cp.state.step, 0);
  auto r2 = run_command(exe("granbeam-run") + " --resume " + interrupted + " --out " + out);
  ASSERT_EQ(r2.code, 0) << r2.output;
  auto r3 = run_command(exe("granbeam-run") + " --config " + scene + " --out " + full);
  ASSERT_EQ(r3.code, 0) << r3.output;
  EXPECT_EQ(state_difference(read_checkpoint(full).state, read_checkpoint(out).state), "");
}
