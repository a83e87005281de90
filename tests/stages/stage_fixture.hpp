#pragma once
// Shared by the stage tests: the smoke beam's three outputs (made once per build, cached next to
// the binaries), stage command lines, observables and a dataset-by-dataset file comparison.
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/core/error.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/hdf5_util.hpp"
#include "sim/membrane/membrane_geometry.hpp"
#include "sim/stages/beam_config.hpp"
#include "tests/cli.hpp"
#include "tests/common.hpp"

namespace granbeam::stage_test {

namespace fs = std::filesystem;
using test_support::CommandResult;
using test_support::exe;
using test_support::run_command;

inline const std::string kSmoke = std::string(GRANBEAM_SOURCE_DIR) + "/experiments/smoke/beam.toml";

inline std::string stage_cmd(const std::string& stage, const std::string& args) {
  return "OMP_NUM_THREADS=1 " + exe("granbeam-" + stage) + " --log-level warn " + args;
}

// packing.h5, jammed.h5 and bending.h5 of the smoke beam, made once per build of the stages.
inline const fs::path& smoke_outputs() {
  static const fs::path dir = [] {
    const auto stamp = fs::last_write_time(exe("granbeam-bend")).time_since_epoch().count() ^
                       fs::last_write_time(kSmoke).time_since_epoch().count();
    const fs::path d = fs::path(GRANBEAM_BIN_DIR) / ("stages_smoke_" + std::to_string(stamp));
    if (fs::exists(d / "bending.h5")) {
      test_support::remove_other_build_caches(d, "stages_smoke_");
      return d;
    }
    const fs::path tmp = d.string() + ".tmp" + std::to_string(::getpid());
    fs::create_directories(tmp);
    const std::string c = " --config " + kSmoke;
    for (const auto& [stage, args] : std::vector<std::pair<std::string, std::string>>{
             {"prepare", c + " --out " + (tmp / "packing.h5").string()},
             {"jam", c + " --in " + (tmp / "packing.h5").string() + " --out " +
                         (tmp / "jammed.h5").string()},
             {"bend", c + " --in " + (tmp / "jammed.h5").string() + " --out " +
                          (tmp / "bending.h5").string()}}) {
      const CommandResult r = run_command(stage_cmd(stage, args));
      if (r.code != 0) throw std::runtime_error(stage + " failed: " + r.output);
    }
    std::error_code ec;
    fs::rename(tmp, d, ec);  // another test process may have won the race: use its outputs
    if (ec) fs::remove_all(tmp);
    test_support::remove_other_build_caches(d, "stages_smoke_");
    return d;
  }();
  return dir;
}

inline BeamConfig smoke_config() {
  return read_beam_config_file(kSmoke);
}

inline std::string smoke_text() {
  std::ifstream src(kSmoke);
  return std::string((std::istreambuf_iterator<char>(src)), {});
}

// The smoke config with `from` replaced by `to`, written to a scratch file.
inline fs::path smoke_variant(const std::string& name, const std::string& from,
                              const std::string& to) {
  std::string text = smoke_text();
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("smoke config lacks " + from);
  text.replace(at, from.size(), to);
  const fs::path p =
      fs::temp_directory_path() / ("gb_" + name + "_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(p) << text;
  return p;
}

inline double volume_fraction(const State& s) {
  double v = 0.0;
  for (double r : s.particles.radius) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return v / enclosed_volume(s.membrane.position, s.membrane.triangles);
}

inline std::vector<double> doubles(const fs::path& file, const std::string& path) {
  const hid_t f = open_granbeam_file(file.string());
  std::vector<double> v = h5::read_doubles(f, path, h5::dataset_shape(f, path));
  H5Fclose(f);
  return v;
}
inline std::vector<long long> int64s(const fs::path& file, const std::string& path) {
  const hid_t f = open_granbeam_file(file.string());
  std::vector<long long> v = h5::read_i64s(f, path, h5::dataset_shape(f, path));
  H5Fclose(f);
  return v;
}
inline std::vector<double> observable(const fs::path& file, const std::string& name) {
  return doubles(file, "/observables/" + name + "/value");
}

// Every dataset path in a file, recursively.
inline std::vector<std::string> dataset_paths(hid_t file) {
  std::vector<std::string> out;
  H5Ovisit2(
      file, H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        if (info->type == H5O_TYPE_DATASET)
          static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
        return 0;
      },
      &out, H5O_INFO_BASIC);
  return out;
}

inline std::vector<char> raw_bytes(hid_t file, const std::string& path) {
  h5::Id ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT));
  h5::Id ft(H5Dget_type(ds));
  h5::Id nt(H5Tget_native_type(ft, H5T_DIR_ASCEND));
  h5::Id sp(H5Dget_space(ds));
  const hssize_t n = H5Sget_simple_extent_npoints(sp);
  std::vector<char> buf(static_cast<std::size_t>(n) * H5Tget_size(nt) + 1, 0);
  if (n > 0 && H5Tis_variable_str(nt) <= 0)
    H5Dread(ds, nt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
  return buf;
}

// "" when both files hold the same datasets with the same shapes and bits, except those for
// which skip(path) is true; else the first difference.
inline std::string file_difference(const fs::path& a, const fs::path& b,
                                   const std::function<bool(const std::string&)>& skip) {
  const hid_t fa = open_granbeam_file(a.string()), fb = open_granbeam_file(b.string());
  std::string diff;
  const auto pa = dataset_paths(fa), pb = dataset_paths(fb);
  std::vector<std::string> ka, kb;
  for (const auto& p : pa)
    if (!skip(p)) ka.push_back(p);
  for (const auto& p : pb)
    if (!skip(p)) kb.push_back(p);
  if (ka != kb) diff = "different dataset lists";
  for (std::size_t k = 0; diff.empty() && k < ka.size(); ++k) {
    if (test_support::dims(fa, ka[k]) != test_support::dims(fb, ka[k]))
      diff = ka[k] + ": shape";
    else if (raw_bytes(fa, ka[k]) != raw_bytes(fb, ka[k]))
      diff = ka[k] + ": values";
  }
  H5Fclose(fa);
  H5Fclose(fb);
  return diff;
}

// Provenance (wall time, host, command line) differs by nature; a wall's `travel` is neighbour
// list bookkeeping that a restart resets with its rebuild (docs/checkpoint-format.md).
inline bool provenance_or_travel(const std::string& p) {
  return p.rfind("/parameters/provenance", 0) == 0 ||
         (p.rfind("/checkpoint/walls/", 0) == 0 && p.size() > 7 &&
          p.compare(p.size() - 7, 7, "/travel") == 0);
}

inline void remove_outputs(const std::string& base) {
  for (const char* s : {".h5", ".h5.xdmf", ".interrupted.h5", ".interrupted.h5.xdmf"})
    fs::remove(base + s);
}

}  // namespace granbeam::stage_test
