// Checkpoint files: provenance, the XDMF sidecar, inspect, the watchdog, and bad files.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include <fmt/format.h>

#include "granbeam_git_version.hpp"
#include "sim/core/error.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/hdf5_util.hpp"
#include "sim/io/sha256.hpp"
#include "tests/cli.hpp"
#include "tests/common.hpp"

using namespace granbeam;
using namespace granbeam::test_support;
namespace fs = std::filesystem;

namespace {

fs::path tmp_dir() {
  const fs::path d = granbeam::test_support::scratch("granbeam_files");
  fs::create_directories(d);
  return d;
}

// A small frictional run with walls, written once per test binary.
const std::string& reference_file() {
  static const std::string path = [] {
    const std::string p = (tmp_dir() / "reference.h5").string();
    auto r =
        run_command(exe("granbeam-run") + " --config " + validation_scene("settling_column.toml") +
                    " --out " + p + " --set run.duration=2e-4 --set run.output_interval=5e-5" +
                    " --set run.output_forces=true");
    EXPECT_EQ(r.code, 0) << r.output;
    return p;
  }();
  return path;
}

std::string file_bytes(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const std::string& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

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

namespace {

// Checks every HDF reference of a sidecar: file name, dataset existence and dimensions.
int check_sidecar(const std::string& h5) {
  const std::string xml = file_bytes(h5 + ".xdmf");
  EXPECT_FALSE(xml.empty());
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  // Every HDF reference: <DataItem Dimensions="D" ... Format="HDF">file:/path</DataItem>
  const std::regex ref(
      "<DataItem Dimensions=\"([0-9 ]+)\"[^>]*Format=\"HDF\">([^:<]+):([^<]+)</DataItem>");
  int refs = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), ref); it != std::sregex_iterator();
       ++it) {
    EXPECT_EQ((*it)[2].str(), fs::path(h5).filename().string());
    const auto shape = h5::dataset_shape(f, (*it)[3].str());
    std::string dims;
    for (std::size_t i = 0; i < shape.size(); ++i) {
      if (i) dims += ' ';
      dims += std::to_string(shape[i]);
    }
    EXPECT_EQ((*it)[1].str(), dims) << (*it)[3].str();
    ++refs;
  }
  // Every frame slice also carries the XDMF 3 selection (read by ParaView's default reader):
  // file:/path|start:stride:count:dataspace, its dataspace the dataset's shape, its count the
  // item's Dimensions, one per hyperslab.
  const std::regex sel(
      "<DataItem Type=\"HyperSlab\" Dimensions=\"([0-9 ]+)\"[^>]*Format=\"HDF\">([^:<]+):([^|<]+)"
      "\\|([0-9 ]+):([0-9 ]+):([0-9 ]+):([0-9 ]+)\n");
  int slabs = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), sel); it != std::sregex_iterator();
       ++it) {
    EXPECT_EQ((*it)[2].str(), fs::path(h5).filename().string());
    EXPECT_EQ((*it)[6].str(), (*it)[1].str()) << (*it)[3].str();
    const auto shape = h5::dataset_shape(f, (*it)[3].str());
    std::string dims;
    for (std::size_t i = 0; i < shape.size(); ++i) {
      if (i) dims += ' ';
      dims += std::to_string(shape[i]);
    }
    EXPECT_EQ((*it)[7].str(), dims) << (*it)[3].str();
    ++slabs;
  }
  std::size_t n_slab = 0;
  for (std::size_t p = xml.find("Type=\"HyperSlab\""); p != std::string::npos;
       p = xml.find("Type=\"HyperSlab\"", p + 1))
    ++n_slab;
  EXPECT_EQ(static_cast<std::size_t>(slabs), n_slab);
  return refs;
}

}  // namespace

TEST(Xdmf, Sidecar_PointsAtExistingDatasetsWithMatchingShapes) {
  const int refs = check_sidecar(reference_file());
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(reference_file().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  const auto times = h5::read_doubles(f, "/particles/grains/position/time", {0});
  // Per frame: the vertex list (id), position, radius, velocity, angular velocity, force, torque,
  // species, id.
  EXPECT_EQ(refs, 9 * static_cast<int>(times.size()));
  const std::string xml = file_bytes(reference_file() + ".xdmf");
  std::size_t n_time = 0;
  for (std::size_t p = xml.find("<Time Value="); p != std::string::npos;
       p = xml.find("<Time Value=", p + 1))
    ++n_time;
  EXPECT_EQ(n_time, times.size());
}

TEST(Xdmf, MembraneSidecar_AddsTriangleSurfacesPointingAtTheMembraneFrames) {
  const std::string out = (tmp_dir() / "membrane.h5").string();
  auto r =
      run_command(exe("granbeam-run") + " --config " + validation_scene("membrane_jamming.toml") +
                  " --out " + out + " --set run.duration=2e-4 --set run.output_interval=1e-4");
  ASSERT_EQ(r.code, 0) << r.output;
  const int refs = check_sidecar(out);
  const std::string xml = file_bytes(out + ".xdmf");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  const auto frames = h5::read_doubles(f, "/particles/grains/position/time", {0}).size();
  // Per frame, grains: vertex list, position, radius, velocity, angular velocity, species, id;
  // membrane: triangles, position, velocity.
  EXPECT_EQ(refs, 10 * static_cast<int>(frames));
  EXPECT_NE(xml.find("TopologyType=\"Triangle\""), std::string::npos);
}

TEST(Inspect, WriteXdmf_RegeneratesTheSidecarTheRunWroteByteForByte) {
  // With and without a membrane: the layout read back from the datasets is the writer's.
  const std::string membrane = (tmp_dir() / "membrane_rewrite.h5").string();
  auto r =
      run_command(exe("granbeam-run") + " --config " + validation_scene("membrane_jamming.toml") +
                  " --out " + membrane + " --set run.duration=2e-4 --set run.output_interval=1e-4");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const std::string& f : {reference_file(), membrane}) {
    const std::string written = file_bytes(f + ".xdmf");
    ASSERT_FALSE(written.empty()) << f;
    fs::remove(f + ".xdmf");
    const CommandResult w = run_command(exe("granbeam-inspect") + " --write-xdmf " + f);
    ASSERT_EQ(w.code, 0) << w.output;
    EXPECT_EQ(file_bytes(f + ".xdmf"), written) << f;
  }
}

TEST(Inspect, JsonSummary_HasDocumentedKeysAndTheCheckpointValues) {
  auto r = run_command(exe("granbeam-inspect") + " --json " + reference_file());
  ASSERT_EQ(r.code, 0) << r.output;
  const LoadedCheckpoint cp = read_checkpoint(reference_file());
  for (const char* key : {"\"stage\":\"run\"", "\"provenance\":{", "\"effects\":[\"contacts\"",
                          "\"datasets\":[", "\"kinetic_energy\":", "\"coordination_number\":"})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
  EXPECT_NE(r.output.find(fmt::format("\"step\":{}", cp.state.step)), std::string::npos);
  EXPECT_NE(r.output.find("\"particle_count\":1000"), std::string::npos);
  auto text = run_command(exe("granbeam-inspect") + " " + reference_file());
  ASSERT_EQ(text.code, 0);
  EXPECT_NE(text.output.find("/checkpoint/particles/position"), std::string::npos);
}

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
