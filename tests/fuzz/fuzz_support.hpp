#pragma once
// The fuzz suite's harness (ctest label `fuzz`): every bad input runs the real executable in a
// folder of its own and must fail cleanly. A clean failure is the expected exit code (2 for bad
// input, 1 for an I/O failure, 3 for a signal), one error line naming the culprit, no crash, no
// HDF5 stack dump, no file left behind in the folder and every pre-existing file (a previous
// output, the inputs) unchanged to the bit (SHA-256).
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sim/io/hdf5_util.hpp"
#include "sim/io/sha256.hpp"
#include "tests/cli.hpp"
#include "tests/common.hpp"

namespace granbeam::fuzz {

namespace fs = std::filesystem;
using test_support::CommandResult;
using test_support::exe;
using test_support::run_command;

// The seed of every generated variant: the suite is deterministic.
inline constexpr std::uint32_t kSeed = 23;

inline std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string file_sha(const fs::path& p) {
  return sha256_hex(read_bytes(p));
}

// A fresh folder for one case (removed first if an earlier run left it).
inline fs::path case_dir(const std::string& name) {
  const fs::path d = test_support::scratch("fuzz_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Regular files below `dir` with their SHA-256 (special files and links by kind; links are not
// followed: the fixtures hold loops).
inline void snapshot_into(const fs::path& root, const fs::path& dir,
                          std::map<std::string, std::string>& out) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const fs::file_status st = fs::symlink_status(e.path());
    const std::string rel = e.path().string().substr(root.string().size());  // no link followed
    if (fs::is_symlink(st)) {
      out[rel] = "symlink to " + fs::read_symlink(e.path()).string();
    } else if (fs::is_regular_file(st)) {
      out[rel] = file_sha(e.path());
    } else if (fs::is_directory(st)) {
      out[rel] = "dir";
      snapshot_into(root, e.path(), out);
    } else {
      out[rel] = "special";
    }
  }
}

inline std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  snapshot_into(dir, dir, out);
  return out;
}

inline int count_lines_with(const std::string& text, const std::string& what) {
  int n = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    if (text.substr(start, end - start).find(what) != std::string::npos) ++n;
    start = end + 1;
  }
  return n;
}

// The line of `text` that holds `what` (the first), or "".
inline std::string line_with(const std::string& text, const std::string& what) {
  const std::size_t at = text.find(what);
  if (at == std::string::npos) return "";
  const std::size_t b = text.rfind('\n', at);
  const std::size_t e = text.find('\n', at);
  return text.substr(
      b == std::string::npos ? 0 : b + 1,
      (e == std::string::npos ? text.size() : e) - (b == std::string::npos ? 0 : b + 1));
}

// Runs `command` in `dir` and checks the clean-failure contract: exit `code`, exactly one line
// with "error" (or, for code 3, "received"), that line naming every string of `culprits`,
// no crash or library dump, and the folder exactly as before (nothing left, nothing changed).
inline CommandResult expect_clean_failure(const fs::path& dir, const std::string& command, int code,
                                          const std::vector<std::string>& culprits,
                                          const std::string& label) {
  const auto before = snapshot(dir);
  const CommandResult r = run_command("cd " + dir.string() + " && timeout 60 " + command);
  EXPECT_EQ(r.code, code) << label << "\n" << command << "\n" << r.output;
  const std::string marker = code == 3 ? "received" : "error";
  EXPECT_EQ(count_lines_with(r.output, marker), 1) << label << "\n" << r.output;
  const std::string line = line_with(r.output, marker);
  for (const std::string& c : culprits)
    EXPECT_NE(line.find(c), std::string::npos)
        << label << ": the message does not name '" << c << "'\n"
        << r.output;
  for (const char* bad : {"HDF5-DIAG", "terminate called", "Segmentation", "what():", "stoul",
                          "stod", "filesystem error", "bad_alloc"})
    EXPECT_EQ(r.output.find(bad), std::string::npos) << label << "\n" << r.output;
  EXPECT_EQ(snapshot(dir), before) << label << ": files were left behind or changed\n" << r.output;
  return r;
}

inline std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

// Seeded offsets in [lo, hi): `count` of them, sorted, distinct where the range allows.
inline std::vector<std::size_t> seeded_offsets(std::size_t lo, std::size_t hi, int count,
                                               std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(lo, hi - 1);
  std::vector<std::size_t> out;
  for (int k = 0; k < count; ++k) out.push_back(pick(rng));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Paths of every dataset of an HDF5 file.
inline std::vector<std::string> dataset_paths(hid_t file) {
  std::vector<std::string> out;
  H5Ovisit(
      file, H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        if (info->type == H5O_TYPE_DATASET)
          static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
        return 0;
      },
      &out);
  return out;
}

struct Chunk {
  std::string dataset;
  haddr_t address = 0;
  hsize_t size = 0;
};

// Where every stored chunk of every dataset lies in the file.
inline std::vector<Chunk> stored_chunks(const fs::path& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::vector<Chunk> out;
  h5::Id f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  for (const std::string& d : dataset_paths(f)) {
    h5::Id ds(H5Dopen2(f, d.c_str(), H5P_DEFAULT));
    h5::Id space(H5Dget_space(ds));
    hsize_t n = 0;
    if (H5Dget_num_chunks(ds, space, &n) < 0) continue;  // contiguous: no chunks
    for (hsize_t k = 0; k < n; ++k) {
      unsigned mask = 0;
      haddr_t addr = 0;
      hsize_t size = 0;
      std::vector<hsize_t> offset(8);
      if (H5Dget_chunk_info(ds, space, k, offset.data(), &mask, &addr, &size) >= 0 && size > 0)
        out.push_back({d, addr, size});
    }
  }
  return out;
}

}  // namespace granbeam::fuzz
