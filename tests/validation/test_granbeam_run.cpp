// granbeam-run end to end: every validation scene runs and writes the H5MD layout.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "tests/cli.hpp"
#include "tests/common.hpp"

namespace fs = std::filesystem;
using granbeam::test_support::dims;

namespace {

std::string bin() {
  return std::string(GRANBEAM_BIN_DIR) + "/granbeam-run";
}

int run(const std::string& args, std::string* output = nullptr) {
  const std::string log = (granbeam::test_support::scratch("granbeam_run_test.log")).string();
  const int rc = std::system((bin() + " " + args + " > " + log + " 2>&1").c_str());
  if (output) {
    std::ifstream in(log);
    output->assign(std::istreambuf_iterator<char>(in), {});
  }
  return WEXITSTATUS(rc);
}

}  // namespace

TEST(GranbeamRun, EveryValidationScene_RunsAndWritesH5mdFrames) {
  const fs::path dir = fs::path(GRANBEAM_SOURCE_DIR) / "experiments/validation";
  const fs::path out_dir = granbeam::test_support::scratch("granbeam_run_scenes");
  fs::create_directories(out_dir);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  int scenes = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    ++scenes;
    const fs::path out = out_dir / (entry.path().stem().string() + ".h5");
    std::string log;
    // 200 steps of each scene, three frames.
    ASSERT_EQ(run("--config " + entry.path().string() + " --out " + out.string() +
                      " --threads 1 --set run.duration=2e-7 --set run.dt=1e-9 "
                      "--set run.output_interval=1e-7",
                  &log),
              0)
        << entry.path() << "\n"
        << log;
    hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0) << out;
    const auto pos = dims(f, "/particles/grains/position/value");
    ASSERT_EQ(pos.size(), 3u) << entry.path();
    EXPECT_EQ(pos[0], 3u);
    EXPECT_EQ(pos[2], 3u);
    EXPECT_EQ(dims(f, "/particles/grains/velocity/value"), pos);
    EXPECT_EQ(dims(f, "/particles/grains/angular_velocity/value"), pos);
    EXPECT_EQ(dims(f, "/particles/grains/position/time"), std::vector<hsize_t>{3});
    EXPECT_EQ(dims(f, "/observables/kinetic_energy/value"), std::vector<hsize_t>{3});
    EXPECT_GT(H5Aexists_by_name(f, "/h5md", "version", H5P_DEFAULT), 0);
    EXPECT_GT(H5Aexists_by_name(f, "/parameters/provenance", "config_sha256", H5P_DEFAULT), 0);
    if (log.find("planes") != std::string::npos) {
      EXPECT_EQ(dims(f, "/observables/walls/plane_0/force/value"), (std::vector<hsize_t>{3, 3}));
    }
    H5Fclose(f);
  }
  EXPECT_GE(scenes, 6);
}

TEST(GranbeamRun, UserDtAboveStabilityLimit_IsRefusedNamingTheLimitingEffect) {
  const std::string scene = granbeam::test_support::validation_scene("head_on_collision.toml");
  const fs::path out = granbeam::test_support::scratch("granbeam_refused.h5");
  fs::remove(out);
  std::string log;
  EXPECT_EQ(run("--config " + scene + " --out " + out.string() + " --set run.dt=1e-4", &log), 2);
  EXPECT_NE(log.find("effect 'contacts'"), std::string::npos) << log;
  EXPECT_NE(log.find("Rayleigh time"), std::string::npos) << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;  // one line
  EXPECT_FALSE(fs::exists(out));
  // The explicit override accepts it.
  EXPECT_EQ(run("--config " + scene + " --out " + out.string() +
                " --set run.dt=1e-5 --set run.dt_override=true --set run.duration=1e-4"),
            0);
  EXPECT_TRUE(fs::exists(out));
}

TEST(GranbeamRun, UnknownKey_FailsWithOneLineNamingKeyAndFile_AndLeavesNoOutput) {
  const std::string scene = granbeam::test_support::validation_scene("head_on_collision.toml");
  const fs::path out = granbeam::test_support::scratch("granbeam_unknown.h5");
  fs::remove(out);
  std::string log;
  EXPECT_EQ(run("--config " + scene + " --out " + out.string() + " --set run.durration=1", &log),
            2);
  EXPECT_NE(log.find("run.durration"), std::string::npos) << log;
  EXPECT_NE(log.find("head_on_collision.toml"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));
}
