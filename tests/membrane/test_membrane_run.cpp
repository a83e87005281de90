// The membrane in granbeam-run output: /particles/membrane frames, mesh and observables.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdlib>
#include <filesystem>

#include "tests/cli.hpp"
#include "tests/common.hpp"

namespace fs = std::filesystem;
using granbeam::test_support::dims;

TEST(MembraneRun, ExampleScene_WritesMembraneFramesMeshAndObservables) {
  const std::string scene =
      std::string(GRANBEAM_SOURCE_DIR) + "/experiments/validation/membrane_jamming.toml";
  const fs::path out = granbeam::test_support::scratch("granbeam_membrane_run.h5");
  fs::remove(out);
  const std::string cmd = std::string(GRANBEAM_BIN_DIR) + "/granbeam-run --config " + scene +
                          " --out " + out.string() +
                          " --threads 1 --set run.duration=2e-7 --set run.dt=1e-9 "
                          "--set run.output_interval=1e-7 > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const auto pos = dims(f, "/particles/membrane/position/value");
  ASSERT_EQ(pos.size(), 3u);
  EXPECT_EQ(pos[0], 3u);  // three frames
  EXPECT_EQ(pos[2], 3u);
  EXPECT_EQ(dims(f, "/particles/membrane/velocity/value"), pos);
  const auto tri = dims(f, "/particles/membrane/triangles");
  const auto edges = dims(f, "/particles/membrane/edges");
  ASSERT_EQ(tri.size(), 2u);
  ASSERT_EQ(edges.size(), 2u);
  // Closed surface: E = 3T/2 and V - E + T = 2.
  EXPECT_EQ(2 * edges[0], 3 * tri[0]);
  EXPECT_EQ(static_cast<long>(pos[1]) - static_cast<long>(edges[0]) + static_cast<long>(tri[0]), 2);
  EXPECT_EQ(dims(f, "/observables/membrane/enclosed_volume/value"), std::vector<hsize_t>{3});
  EXPECT_EQ(dims(f, "/observables/membrane/pressure_force/value"), (std::vector<hsize_t>{3, 3}));
  EXPECT_EQ(dims(f, "/observables/walls/plane_0/force/value"), (std::vector<hsize_t>{3, 3}));
  H5Fclose(f);
}
