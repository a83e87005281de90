#pragma once
// Shared by the validation tests of output files (checkpoint, provenance, XDMF, inspect,
// watchdog, HDF5 attributes): a scratch folder, one reference run, and file bytes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/cli.hpp"
#include "tests/common.hpp"

namespace granbeam::test_support {

inline std::filesystem::path tmp_dir() {
  const std::filesystem::path d = granbeam::test_support::scratch("granbeam_files");
  std::filesystem::create_directories(d);
  return d;
}

// A small frictional run with walls, written once per test process.
inline const std::string& reference_file() {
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

inline std::string file_bytes(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline void write_bytes(const std::string& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace granbeam::test_support
