#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "sim/io/trajectory_writer.hpp"
#include "tests/common.hpp"

using namespace granbeam;
namespace fs = std::filesystem;

TEST(TrajectoryWriter, UnfinishedOutput_LeavesNoFileUnderEitherName) {
  const fs::path out = granbeam::test_support::scratch("granbeam_unfinished.h5");
  fs::remove(out);
  Scene s = test_support::load_validation("head_on_collision.toml");
  Simulation& sim = test_support::start(s);
  std::string tmp;
  {
    TrajectoryWriter w(out.string(), sim, {});
    w.write_frame(sim);
    tmp = w.temporary_path();
    EXPECT_TRUE(fs::exists(tmp));
    EXPECT_FALSE(fs::exists(out));
  }  // destroyed without finish(), as when a run throws
  EXPECT_FALSE(fs::exists(tmp));
  EXPECT_FALSE(fs::exists(out));
}
