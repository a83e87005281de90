// Fuzz family "HDF5 damage": checkpoints with wrong contents (ids, indices, counts, types,
// non-finite values, an edited config), flipped bits at seeded offsets and in every stored chunk,
// truncations. Every reader fails with exit 2 naming the file, or (a flip in unused bytes)
// gives exactly the undamaged result; nothing is left behind.
#include <functional>

#include "sim/io/checkpoint.hpp"
#include "tests/fuzz/edit_files.hpp"
#include "tests/fuzz/fixtures.hpp"

using namespace granbeam;
using namespace granbeam::fuzz;

namespace {

struct Edit {
  std::string name;
  std::function<void(const fs::path&)> apply;
  std::vector<std::string> culprits;  // what the message must name (besides the file)
};

const std::string kP = "/checkpoint/particles/";
const std::string kM = "/checkpoint/membrane/";

// The grain-membrane spring history replaced by one contact of `particle` on `triangle`.
void one_membrane_contact(const fs::path& f, unsigned particle, unsigned triangle) {
  replace_u32s(f, kM + "contact_particle", {particle}, {1});
  replace_u32s(f, kM + "contact_triangle", {triangle}, {1});
  const std::vector<double> v{1e-3, 0.0, 0.0};
  replace_dataset(f, kM + "contact_point", v, {1, 3}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
  replace_dataset(f, kM + "contact_spring", v, {1, 3}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}

// Edits of a checkpoint that keep it a readable HDF5 file with valid checksums.
std::vector<Edit> content_edits() {
  auto ids = [](const fs::path& f, unsigned add, bool zero) {
    auto v = u32s_of(f, kP + "id");
    for (unsigned& x : v) x = zero ? 0u : x + add;
    replace_u32s(f, kP + "id", v);
  };
  auto scale_first = [](const std::string& ds, double value) {
    return [ds, value](const fs::path& f) {
      auto v = doubles_of(f, ds);
      v[0] = value;
      replace_doubles(f, ds, v);
    };
  };
  return {
      {"ids + 4e9", [&](const fs::path& f) { ids(f, 4000000000u, false); }, {kP + "id"}},
      {"all-zero ids", [&](const fs::path& f) { ids(f, 0, true); }, {kP + "id"}},
      {"membrane contact naming no particle",
       [](const fs::path& f) { one_membrane_contact(f, 1000000, 0); },
       {"contact_particle"}},
      {"membrane contact naming no triangle",
       [](const fs::path& f) { one_membrane_contact(f, 0, 4000000000u); },
       {"contact_triangle"}},
      {"triangle naming no vertex",
       [](const fs::path& f) {
         auto v = u32s_of(f, kM + "triangles");
         v[4] = 1u << 30;
         replace_u32s(f, kM + "triangles", v);
       },
       {"triangles"}},
      {"NaN position", scale_first(kP + "position", std::nan("")), {kP + "position"}},
      {"infinite velocity", scale_first(kP + "velocity", INFINITY), {kP + "velocity"}},
      {"spin of 1e300 rad/s", scale_first(kP + "angular_velocity", 1e300), {"spins"}},
      {"negative radius", scale_first(kP + "radius", -1e-3), {"radius"}},
      {"NaN membrane position", scale_first(kM + "position", std::nan("")), {kM + "position"}},
      {"float32 positions",
       [](const fs::path& f) {
         const auto v = doubles_of(f, kP + "position");
         replace_dataset(f, kP + "position", v, shape_of(f, kP + "position"), H5T_IEEE_F32LE,
                         H5T_NATIVE_DOUBLE);
       },
       {kP + "position", "float32"}},
      {"int64 positions",
       [](const fs::path& f) {
         const auto v = doubles_of(f, kP + "position");
         std::vector<long long> w(v.begin(), v.end());
         replace_dataset(f, kP + "position", w, shape_of(f, kP + "position"), H5T_STD_I64LE,
                         H5T_NATIVE_LLONG);
       },
       {kP + "position", "int64"}},
      {"pair key naming no particle",
       [](const fs::path& f) {
         std::vector<unsigned long long> key{(1ULL << 32) | 999999ULL};
         replace_dataset(f, "/checkpoint/contacts/pairs/key", key, {1}, H5T_STD_U64LE,
                         H5T_NATIVE_ULLONG);
         std::vector<double> s{1e-9, 0, 0};
         replace_dataset(f, "/checkpoint/contacts/pairs/spring", s, {1, 3}, H5T_IEEE_F64LE,
                         H5T_NATIVE_DOUBLE);
       },
       {"pairs/key"}},
      {"particle count attribute off by one",
       [](const fs::path& f) {
         replace_int_attribute(f, "/checkpoint", "particle_count",
                               static_cast<long long>(shape_of(f, kP + "radius")[0]) + 1);
       },
       {"shape"}},
      {"dt = 0",
       [](const fs::path& f) { replace_double_attribute(f, "/checkpoint", "dt", 0.0); },
       {"implausible"}},
      {"unknown status",
       [](const fs::path& f) { replace_string_attribute(f, "/checkpoint", "status", "done"); },
       {"status"}},
      {"edited config (one digit)",
       [](const fs::path& f) {
         H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
         std::string text;
         {
           h5::Id h(H5Fopen(f.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
           text = h5::read_string_dataset(h, "/parameters/config_toml");
         }
         const std::size_t at = text.find("count = 40");
         ASSERT_NE(at, std::string::npos) << text;
         text.replace(at, 10, "count = 41");
         replace_string_dataset(f, "/parameters/config_toml", text);
       },
       {"config_toml", "SHA-256"}},
  };
}

}  // namespace

TEST(FuzzHdf5, Resume_CheckpointWithWrongContents_IsRefusedNamingTheFileAndTheDataset) {
  for (const Edit& e : content_edits()) {
    const fs::path d = case_dir("content");
    const fs::path f = copy_fixture("part.h5", d);
    e.apply(f);
    write_bytes(d / "o.h5", "previous output\n");
    std::vector<std::string> culprits = e.culprits;
    culprits.push_back("part.h5");
    expect_clean_failure(d, exe("granbeam-run") + " --resume part.h5 --out o.h5", 2, culprits,
                         e.name);
    fs::remove_all(d);
  }
}

TEST(FuzzHdf5, Jam_PackingWithWrongContents_IsRefusedBeforeAnyWork) {
  // The two crashes (SIGSEGV in the membrane contacts, <out>.tmp.<pid> left behind) and the
  // silent acceptances, through the stage that reads the packing.
  const std::vector<std::string> wanted = {
      "ids + 4e9",    "all-zero ids",      "membrane contact naming no particle",
      "NaN position", "float32 positions", "int64 positions"};
  for (const Edit& e : content_edits()) {
    if (std::find(wanted.begin(), wanted.end(), e.name) == wanted.end()) continue;
    const fs::path d = case_dir("jam_content");
    const fs::path f = copy_fixture("packing.h5", d);
    e.apply(f);
    std::vector<std::string> culprits = e.culprits;
    culprits.push_back("packing.h5");
    expect_clean_failure(d,
                         stage("jam", "--config " + kTinyBeam + " --in packing.h5 --out jammed.h5"),
                         2, culprits, "jam: " + e.name);
    fs::remove_all(d);
  }
}

TEST(FuzzHdf5, EveryDatasetOfEveryOutput_CarriesAFletcher32Checksum) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  for (const char* name : {"run.h5", "packing.h5", "jammed.h5"}) {
    h5::Id f(H5Fopen((fixtures() / name).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    ASSERT_TRUE(f.valid());
    int checked = 0;
    for (const std::string& p : dataset_paths(f)) {
      h5::Id ds(H5Dopen2(f, p.c_str(), H5P_DEFAULT));
      h5::Id space(H5Dget_space(ds));
      if (H5Sget_simple_extent_npoints(space) == 0) continue;  // no data to protect
      h5::Id dcpl(H5Dget_create_plist(ds));
      unsigned flags = 0;
      std::size_t nelmts = 0;
      unsigned values[8];
      char fname[64];
      unsigned config = 0;
      EXPECT_GE(H5Pget_filter_by_id2(dcpl, H5Z_FILTER_FLETCHER32, &flags, &nelmts, values,
                                     sizeof fname, fname, &config),
                0)
          << name << ": " << p << " has no Fletcher-32 checksum";
      ++checked;
    }
    EXPECT_GT(checked, 20) << name;
  }
}

TEST(FuzzHdf5, Inspect_FlippedByteInAnyStoredChunk_IsRejectedNamingTheFile) {
  // One seeded byte in one chunk of every dataset: the reader that reads everything (inspect)
  // and, for the particle data, the analysis that reads the radii reject it.
  const fs::path src = fixtures() / "run.h5";
  const std::string good = read_bytes(src);
  std::map<std::string, Chunk> first_chunk;
  for (const Chunk& c : stored_chunks(src)) first_chunk.emplace(c.dataset, c);
  ASSERT_GT(first_chunk.size(), 20u);
  std::mt19937 rng(kSeed);
  for (const auto& [ds, c] : first_chunk) {
    const fs::path d = case_dir("chunk_flip");
    std::string bad = good;
    const std::size_t at =
        c.address + std::uniform_int_distribution<std::size_t>(0, c.size - 1)(rng);
    bad[at] = static_cast<char>(bad[at] ^ (1 << (rng() % 8)));
    write_bytes(d / "run.h5", bad);
    expect_clean_failure(d, exe("granbeam-inspect") + " run.h5", 2, {"run.h5", ds},
                         ds + fmt::format(" byte {}", at));
    if (ds == "/particles/grains/radius")
      expect_clean_failure(d, exe("granbeam-analyze") + " voronoi --in run.h5 --out v.dat", 2,
                           {"run.h5"}, "voronoi, " + ds);
    fs::remove_all(d);
  }
}

TEST(FuzzHdf5, Resume_ByteFlipsAtSeededOffsets_FailCleanlyOrResumeExactly) {
  const fs::path src = fixtures() / "part.h5";
  const std::string good = read_bytes(src);
  const State reference = read_checkpoint((fixtures() / "run.h5").string()).state;
  int refused = 0, exact = 0;
  for (std::size_t at : seeded_offsets(0, good.size(), 40, kSeed)) {
    const fs::path d = case_dir("flip");
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    write_bytes(d / "part.h5", bad);
    const std::string cmd = exe("granbeam-run") + " --resume part.h5 --out o.h5 --log-level warn";
    const CommandResult r = run_command("cd " + d.string() + " && timeout 60 " + cmd);
    if (r.code == 0) {
      // Unused bytes: the continuation is exactly the undamaged one.
      EXPECT_EQ(
          test_support::state_difference(read_checkpoint((d / "o.h5").string()).state, reference),
          "")
          << "flip at byte " << at;
      ++exact;
    } else {
      fs::remove(d / "o.h5");
      expect_clean_failure(d, cmd, 2, {"part.h5"}, fmt::format("flip at byte {}", at));
      ++refused;
    }
    fs::remove_all(d);
  }
  // Most of the file is frames, which a resume of granbeam-run does not read.
  EXPECT_GT(refused, 10) << exact << " flips were harmless";
}

TEST(FuzzHdf5, ReadersOfTruncatedFiles_FailCleanlyNamingTheFile) {
  const std::string good = read_bytes(fixtures() / "part.h5");
  for (std::size_t at : seeded_offsets(0, good.size(), 8, kSeed + 1)) {
    const fs::path d = case_dir("truncated");
    write_bytes(d / "part.h5", good.substr(0, at));
    expect_clean_failure(d, exe("granbeam-run") + " --resume part.h5 --out o.h5", 2, {"part.h5"},
                         fmt::format("truncated at {}", at));
    expect_clean_failure(d, exe("granbeam-inspect") + " part.h5", 2, {"part.h5"},
                         fmt::format("inspect truncated at {}", at));
    fs::remove_all(d);
  }
}

TEST(FuzzHdf5, Inspect_FileDamagedNearItsEnd_FailsOrListsEveryDataset) {
  // Damage in the last tenth of the file: inspect either fails naming the file or (unused
  // bytes) prints exactly the undamaged listing; it never lists fewer datasets with exit 0.
  const fs::path src = fixtures() / "run.h5";
  const std::string good = read_bytes(src);
  const CommandResult clean = run_command(exe("granbeam-inspect") + " --json " + src.string());
  ASSERT_EQ(clean.code, 0) << clean.output;
  const std::string clean_datasets = clean.output.substr(clean.output.find("\"datasets\""));
  for (std::size_t at : seeded_offsets(good.size() * 9 / 10, good.size(), 30, kSeed + 2)) {
    const fs::path d = case_dir("near_end");
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x04);
    write_bytes(d / "run.h5", bad);
    const CommandResult r =
        run_command(exe("granbeam-inspect") + " --json " + (d / "run.h5").string());
    if (r.code == 0)
      EXPECT_EQ(r.output.substr(r.output.find("\"datasets\"")), clean_datasets)
          << "flip at byte " << at;
    else
      expect_clean_failure(d, exe("granbeam-inspect") + " run.h5", 2, {"run.h5"},
                           fmt::format("near-end flip at {}", at));
    fs::remove_all(d);
  }
}
