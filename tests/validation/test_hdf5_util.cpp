// String attributes (sim/io/hdf5_util.*): written as variable-length UTF-8, and the old
// fixed-length ones still read.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <string>
#include <vector>

#include "sim/io/checkpoint.hpp"
#include "sim/io/hdf5_util.hpp"
#include "sim/io/sha256.hpp"
#include "tests/cli.hpp"
#include "tests/validation/output_files.hpp"

using namespace granbeam;
using namespace granbeam::test_support;

namespace {

// Every attribute of a file: its path ("object@name"), whether it is a string, and if so whether
// variable-length and its character set.
struct AttributeKind {
  std::string where;
  bool string = false, variable = false, utf8 = false;
};

std::vector<AttributeKind> attribute_kinds(const std::string& path) {
  struct Visit {
    std::vector<AttributeKind> out;
  } v;
  h5::Id f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  H5Ovisit2(
      f, H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t obj, const char* name, const H5O_info_t*, void* data) -> herr_t {
        H5Aiterate_by_name(
            obj, name, H5_INDEX_NAME, H5_ITER_INC, nullptr,
            [](hid_t loc, const char* attr, const H5A_info_t*, void* d) -> herr_t {
              h5::Id a(H5Aopen(loc, attr, H5P_DEFAULT));
              h5::Id t(H5Aget_type(a));
              AttributeKind k;
              char obj_name[512] = {0};
              H5Iget_name(loc, obj_name, sizeof obj_name);
              k.where = std::string(obj_name) + "@" + attr;
              k.string = H5Tget_class(t) == H5T_STRING;
              k.variable = k.string && H5Tis_variable_str(t) > 0;
              k.utf8 = k.string && H5Tget_cset(t) == H5T_CSET_UTF8;
              static_cast<Visit*>(d)->out.push_back(k);
              return 0;
            },
            data, H5P_DEFAULT);
        return 0;
      },
      &v, H5O_INFO_BASIC);
  return v.out;
}

}  // namespace

TEST(StringAttributes, EveryStringAttributeOfAnOutput_IsVariableLengthUtf8) {
  // Variable-length UTF-8 is what h5py hands back as str (fixed-length gives bytes, b'm').
  const auto kinds = attribute_kinds(reference_file());
  std::size_t strings = 0;
  for (const AttributeKind& k : kinds) {
    if (!k.string) continue;
    ++strings;
    EXPECT_TRUE(k.variable) << k.where;
    EXPECT_TRUE(k.utf8) << k.where;
  }
  // The units of every dataset with one, the provenance, the H5MD header, ...: dozens.
  EXPECT_GT(strings, 30u);
}

TEST(StringAttributes, AFileWrittenWithFixedLengthStrings_IsStillReadAndResumed) {
  // tests/data/schema1_fixed_length_strings.h5: experiments/validation/head_on_collision.toml as
  // written by granbeam-run before the attributes became variable-length (build fe1d1df).
  const std::string old =
      std::string(GRANBEAM_SOURCE_DIR) + "/tests/data/schema1_fixed_length_strings.h5";
  std::size_t fixed = 0;
  for (const AttributeKind& k : attribute_kinds(old)) fixed += k.string && !k.variable;
  ASSERT_GT(fixed, 30u) << "the committed file is no longer of the old kind";
  const LoadedCheckpoint cp = read_checkpoint(old);
  EXPECT_EQ(cp.meta.status, "complete");
  EXPECT_EQ(cp.config_sha256, sha256_hex(cp.config_toml));
  EXPECT_EQ(cp.state.particles.size(), 2u);
  const CommandResult in = run_command(exe("granbeam-inspect") + " --json " + old);
  EXPECT_EQ(in.code, 0) << in.output;
  EXPECT_NE(in.output.find("\"status\":\"complete\""), std::string::npos) << in.output;
  // The analyses read its provenance attributes as before.
  const std::string out = (tmp_dir() / "old_provenance.dat").string();
  const CommandResult r =
      run_command(exe("granbeam-analyze") + " provenance --in " + old + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string table = file_bytes(out);
  EXPECT_NE(table.find("config_sha256=" + cp.config_sha256 + " git_describe=e992a9b"),
            std::string::npos)
      << table;
}
