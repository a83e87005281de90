// Reading checkpoints (sim/io/checkpoint.*): missing, foreign, wrong-schema, truncated and
// damaged files.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "sim/core/error.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/hdf5_util.hpp"
#include "tests/cli.hpp"
#include "tests/validation/output_files.hpp"

using namespace granbeam;
using namespace granbeam::test_support;
namespace fs = std::filesystem;

TEST(BadFiles, MissingForeignAndWrongSchemaFiles_GiveOneLineErrorsNamingTheFile) {
  auto resume = [](const std::string& in) {
    return run_command(exe("granbeam-run") + " --resume " + in + " --out " +
                       (tmp_dir() / "x.h5").string());
  };
  auto one_line_naming = [](const CommandResult& r, const std::string& file,
                            const std::string& what) {
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(what), std::string::npos) << r.output;
  };
  one_line_naming(resume("/nonexistent/cp.h5"), "/nonexistent/cp.h5", "does not exist");
  const std::string text = (tmp_dir() / "text.h5").string();
  write_bytes(text, "not hdf5 at all\n");
  one_line_naming(resume(text), text, "not a readable HDF5 file");
  const std::string foreign = (tmp_dir() / "foreign.h5").string();
  {
    h5::Id f(H5Fcreate(foreign.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    const double x = 1.0;
    h5::write_doubles(f, "data", {1}, &x);
  }
  one_line_naming(resume(foreign), foreign, "not a granbeam file");
  const std::string schema = (tmp_dir() / "schema.h5").string();
  fs::copy_file(reference_file(), schema, fs::copy_options::overwrite_existing);
  {
    h5::Id f(H5Fopen(schema.c_str(), H5F_ACC_RDWR, h5::file_access_plist()));
    h5::Id cp(H5Gopen2(f, "/checkpoint", H5P_DEFAULT));
    H5Adelete(cp, "schema_version");
    h5::write_int_attribute(cp, "schema_version", 99);
  }
  one_line_naming(resume(schema), schema, "schema version 99");
  auto inspect = run_command(exe("granbeam-inspect") + " " + foreign);
  one_line_naming(inspect, foreign, "not a granbeam file");
}

TEST(BadFiles, TruncatedAndBitFlippedCheckpoints_FailCleanlyOrRestoreExactly) {
  const std::string good = file_bytes(reference_file());
  ASSERT_GT(good.size(), 10000u);
  const LoadedCheckpoint ref = read_checkpoint(reference_file());
  const std::string bad = (tmp_dir() / "damaged.h5").string();
  int clean_errors = 0, exact = 0;
  // Truncation at several offsets: always an error.
  for (double frac : {0.0, 0.001, 0.1, 0.5, 0.9, 0.999}) {
    write_bytes(bad, good.substr(0, static_cast<std::size_t>(frac * good.size())));
    try {
      read_checkpoint(bad);
      ADD_FAILURE() << "truncation at " << frac << " was not detected";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos);
      ++clean_errors;
    }
  }
  // Byte flips across the file: either detected (checksums on data and metadata) or harmless
  // (unused bytes), in which case the state restored is exactly the original.
  for (int k = 1; k < 40; ++k) {
    std::string d = good;
    const std::size_t at = d.size() * static_cast<std::size_t>(k) / 40;
    d[at] = static_cast<char>(d[at] ^ 0x5a);
    write_bytes(bad, d);
    try {
      const LoadedCheckpoint cp = read_checkpoint(bad);
      EXPECT_EQ(state_difference(cp.state, ref.state), "") << "flip at byte " << at;
      ++exact;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos);
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
      ++clean_errors;
    }
  }
  EXPECT_GT(clean_errors, 6);
  // And through the executable: exit 2 with one line, never a crash or an HDF5 stack dump.
  std::string d = good;
  d[good.size() / 2] ^= 0x5a;
  write_bytes(bad, d);
  auto r = run_command(exe("granbeam-run") + " --resume " + bad + " --out " +
                       (tmp_dir() / "y.h5").string());
  EXPECT_TRUE(r.code == 2 || r.code == 0) << r.output;
  EXPECT_EQ(r.output.find("HDF5-DIAG"), std::string::npos) << r.output;
}
