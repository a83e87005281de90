#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sim/core/error.hpp"
#include "sim/io/lammps_data.hpp"
#include "tests/common.hpp"

using namespace granbeam;
namespace fs = std::filesystem;

TEST(LammpsData, PeerBenchmarkFile_Has10000SpheresInItsBox) {
  const std::string path =
      std::string(GRANBEAM_SOURCE_DIR) + "/experiments/bench/dense_packing_10k.data";
  const LammpsData d = read_lammps_data(path);
  ASSERT_EQ(d.atoms.size(), 10000u);
  EXPECT_EQ(d.atoms.front().id, 1);
  EXPECT_EQ(d.atoms.back().id, 10000);
  for (const auto& a : d.atoms) {
    ASSERT_GE(a.diameter, 4.4e-3 - 1e-9);
    ASSERT_LE(a.diameter, 5.0e-3 + 1e-9);
    ASSERT_GE(a.position.x, d.box_lo.x);
    ASSERT_LE(a.position.z, d.box_hi.z);
  }
  EXPECT_NEAR(d.box_hi.x, 0.095289330597, 1e-12);
}

TEST(LammpsData, TruncatedFile_IsRejectedNamingTheFile) {
  const fs::path p = granbeam::test_support::scratch("truncated.data");
  {
    std::ofstream out(p);
    out << "comment\n\n3 atoms\n\nAtoms # sphere\n\n1 1 0.004 2000 0 0 0\n";
  }
  try {
    read_lammps_data(p.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated.data"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("3 atoms"), std::string::npos);
  }
}
