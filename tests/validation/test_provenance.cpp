// Provenance (sim/io/provenance.*): what every output records about what made it and its cost.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <string>

#include "granbeam_git_version.hpp"
#include "sim/io/hdf5_util.hpp"
#include "sim/io/sha256.hpp"
#include "tests/validation/output_files.hpp"

using namespace granbeam;
using namespace granbeam::test_support;

TEST(Provenance, EveryOutput_CarriesVersionConfigHashEnvironmentAndCost) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(reference_file().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  ASSERT_TRUE(f.valid());
  h5::Id g(H5Gopen2(f, "/parameters/provenance", H5P_DEFAULT));
  ASSERT_TRUE(g.valid());
  const std::string config = h5::read_string_dataset(f, "/parameters/config_toml");
  EXPECT_EQ(h5::read_string_attribute(g, "config_sha256"), sha256_hex(config));
  EXPECT_EQ(h5::read_string_attribute(g, "git_describe"), GRANBEAM_GIT_DESCRIBE);
  for (const char* k : {"compiler", "hdf5_version", "eigen_version", "command_line", "host",
                        "start_time", "end_time"})
    EXPECT_FALSE(h5::read_string_attribute(g, k).empty()) << k;
  EXPECT_TRUE(h5::has_attribute(g, "slurm_job_id"));
  EXPECT_GT(h5::read_double_attribute(g, "wall_time"), 0.0);
  EXPECT_GT(h5::read_double_attribute(g, "cpu_time"), 0.0);
  EXPECT_GT(h5::read_double_attribute(g, "particle_steps_per_second"), 0.0);
  EXPECT_GT(h5::read_int_attribute(g, "steps"), 0);
  EXPECT_EQ(h5::read_int_attribute(g, "threads"), 1);
  EXPECT_NE(h5::read_string_attribute(g, "command_line").find("--set run.duration=2e-4"),
            std::string::npos);
}
