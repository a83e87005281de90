#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sim/core/error.hpp"
#include "sim/core/rng.hpp"
#include "sim/io/lammps_data.hpp"
#include "sim/io/sha256.hpp"
#include "sim/io/trajectory_writer.hpp"
#include "tests/common.hpp"

using namespace granbeam;
namespace fs = std::filesystem;

TEST(Sha256, KnownVectors_MatchFips180) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Rng, SameSeed_SameStream_AndUniformMeanIsHalf) {
  Rng a(42), b(42), c(43);
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const double x = a.uniform();
    EXPECT_EQ(x, b.uniform());
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
    sum += x;
  }
  EXPECT_NE(a.next(), c.next());
  // Mean of 1e5 uniforms: standard error 0.29/sqrt(1e5) = 9e-4; 5 sigma.
  EXPECT_NEAR(sum / 100000, 0.5, 4.6e-3);
}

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
