#include "analysis/granbeam_file.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <cmath>
#include <limits>
#include <sstream>

#include "sim/core/error.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/schema.hpp"

namespace granbeam::analysis {

namespace {
std::vector<Vec3> to_vec3(const std::vector<double>& v) {
  std::vector<Vec3> out(v.size() / 3);
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = {v[3 * k], v[3 * k + 1], v[3 * k + 2]};
  return out;
}
}  // namespace

GranbeamFile::GranbeamFile(const std::string& path) : path_(path), file_(open_granbeam_file(path)) {
  try {
    if (h5::exists(file_, schema::kProvenance)) {
      h5::Id prov(H5Oopen(file_, schema::kProvenance, H5P_DEFAULT));
      if (h5::has_attribute(prov, "config_sha256"))
        config_sha256_ = h5::read_string_attribute(prov, "config_sha256");
      if (h5::has_attribute(prov, "git_describe"))
        git_describe_ = h5::read_string_attribute(prov, "git_describe");
    }
    if (h5::exists(file_, schema::kCheckpoint)) {
      h5::Id cp(H5Oopen(file_, schema::kCheckpoint, H5P_DEFAULT));
      if (h5::has_attribute(cp, "status")) status_ = h5::read_string_attribute(cp, "status");
    }
    if (h5::exists(file_, schema::grain_series(schema::name::kPosition))) {
      const auto shape = h5::dataset_shape(file_, schema::grain_series(schema::name::kPosition));
      if (shape.size() != 3 || shape[2] != 3)
        throw std::runtime_error(
            fmt::format("{} is not [frames][N][3]", schema::grain_series(schema::name::kPosition)));
      frames_ = shape[0], particles_ = shape[1];
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

void GranbeamFile::fail(const std::string& what) const {
  throw InputError(fmt::format("{}: {}", path_, what));
}

std::size_t GranbeamFile::frame_index(long frame) const {
  const long n = static_cast<long>(frames_);
  const long k = frame < 0 ? n + frame : frame;
  if (frames_ == 0)
    fail(fmt::format("has no frames ({})", schema::grain_series(schema::name::kPosition)));
  if (k < 0 || k >= n) fail(fmt::format("frame {} does not exist ({} frames)", frame, frames_));
  return static_cast<std::size_t>(k);
}

std::vector<double> GranbeamFile::frame_slab(const std::string& dataset, std::size_t frame,
                                             std::size_t per_frame) const {
  h5::Id ds(H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT));
  if (!ds.valid()) fail(fmt::format("has no dataset {}", dataset));
  h5::Id space(H5Dget_space(ds));
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 1)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  start[0] = frame, count[0] = 1;
  hsize_t total = 1;
  for (std::size_t k = 1; k < dims.size(); ++k) total *= dims[k];
  if (rank < 1 || frame >= dims[0] || total != per_frame)
    fail(fmt::format("{} has an unexpected shape", dataset));
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  h5::Id mem(H5Screate_simple(1, &total, nullptr));
  std::vector<double> out(per_frame);
  if (H5Dread(ds, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, out.data()) < 0)
    fail(fmt::format("cannot read {} (corrupt?)", dataset));
  return out;
}

std::vector<Vec3> GranbeamFile::positions(long frame) const {
  return to_vec3(frame_slab(schema::grain_series(schema::name::kPosition), frame_index(frame),
                            3 * particles_));
}

std::vector<double> GranbeamFile::radii(long frame) const {
  const std::size_t k = frame_index(frame);
  try {
    if (h5::exists(file_, schema::grain_series(schema::name::kRadius)))
      return frame_slab(schema::grain_series(schema::name::kRadius), k, particles_);
    return h5::read_doubles(file_, schema::join(schema::kGrains, schema::name::kRadius),
                            {particles_});
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

double GranbeamFile::frame_time(long frame) const {
  const std::size_t k = frame_index(frame);
  try {
    return h5::read_doubles(
        file_, schema::grain_series(schema::name::kPosition, schema::name::kTime), {frames_})[k];
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

std::vector<double> GranbeamFile::frame_times() const {
  if (frames_ == 0)
    fail(fmt::format("has no frames ({})", schema::grain_series(schema::name::kPosition)));
  try {
    return h5::read_doubles(
        file_, schema::grain_series(schema::name::kPosition, schema::name::kTime), {frames_});
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

bool GranbeamFile::has_observable(const std::string& name) const {
  return h5::exists(file_, schema::join(schema::observable(name), schema::name::kValue));
}

Series GranbeamFile::observable(const std::string& name) const {
  const std::string g = schema::observable(name);
  if (!h5::exists(file_, g)) fail(fmt::format("has no observable {}", g));
  try {
    Series s;
    s.value = h5::read_doubles(file_, g + "/value", {0});
    s.time = h5::read_doubles(file_, g + "/time", {s.value.size()});
    return s;
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

std::string GranbeamFile::config_value(const std::string& key) const {
  std::string text;
  try {
    text = h5::read_string_dataset(file_, schema::kConfigEffective);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  std::istringstream in(text);
  std::string line;
  const std::string prefix = key + " = ";
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
  const std::string beam = beam_config_value(key);
  if (!beam.empty()) return beam;
  fail(fmt::format("config key '{}' neither in {} nor in the stored beam config", key,
                   schema::kConfigEffective));
}

std::string GranbeamFile::beam_config_value(const std::string& key) const {
  if (!h5::exists(file_, schema::kConfigToml)) return "";
  try {
    const toml::table scene = toml::parse(h5::read_string_dataset(file_, schema::kConfigToml));
    const auto text = scene["stage"]["beam_config"].value<std::string>();
    if (!text) return "";
    const toml::table beam = toml::parse(*text);
    const toml::node_view<const toml::node> v = beam.at_path(key);
    if (const auto d = v.value<double>()) return fmt::format("{:.17g}", *d);
    if (const auto b = v.value<bool>()) return *b ? "true" : "false";
    if (const auto t = v.value<std::string>()) return *t;
    return "";
  } catch (const std::exception& e) {
    fail(fmt::format("stored beam config unreadable: {}", e.what()));
  }
}

double GranbeamFile::provenance_number(const std::string& attribute) const {
  try {
    if (!h5::exists(file_, schema::kProvenance)) return std::numeric_limits<double>::quiet_NaN();
    h5::Id prov(H5Oopen(file_, schema::kProvenance, H5P_DEFAULT));
    if (!h5::has_attribute(prov, attribute)) return std::numeric_limits<double>::quiet_NaN();
    return h5::read_double_attribute(prov, attribute);
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

std::string GranbeamFile::provenance_text(const std::string& attribute) const {
  try {
    if (!h5::exists(file_, schema::kProvenance)) return "unknown";
    h5::Id prov(H5Oopen(file_, schema::kProvenance, H5P_DEFAULT));
    if (!h5::has_attribute(prov, attribute)) return "unknown";
    return h5::read_string_attribute(prov, attribute);
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

double GranbeamFile::config_number(const std::string& key) const {
  const std::string v = config_value(key);
  try {
    std::size_t used = 0;
    const double d = std::stod(v, &used);
    if (used == v.size()) return d;
  } catch (const std::exception&) {
  }
  fail(fmt::format("config key '{}' = {} is not a number", key, v));
}

void GranbeamFile::final_planes(std::vector<Vec3>& point, std::vector<Vec3>& normal) const {
  point.clear(), normal.clear();
  if (!h5::exists(file_, schema::join(schema::kPlanes, "point"))) return;
  try {
    point = to_vec3(h5::read_doubles(file_, schema::join(schema::kPlanes, "point"), {0, 3}));
    normal = to_vec3(
        h5::read_doubles(file_, schema::join(schema::kPlanes, "normal"), {point.size(), 3}));
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

void GranbeamFile::final_membrane(std::vector<Vec3>& vertex,
                                  std::vector<std::array<std::uint32_t, 3>>& triangle) const {
  vertex.clear(), triangle.clear();
  if (!h5::exists(file_, schema::join(schema::kCheckpointMembrane, schema::name::kPosition)))
    return;
  try {
    vertex = to_vec3(h5::read_doubles(
        file_, schema::join(schema::kCheckpointMembrane, schema::name::kPosition), {0, 3}));
    const auto nt = h5::dataset_shape(
        file_, schema::join(schema::kCheckpointMembrane, schema::name::kTriangles));
    if (nt.size() != 2 || nt[1] != 3)
      fail(fmt::format("{} is not [T][3]",
                       schema::join(schema::kCheckpointMembrane, schema::name::kTriangles)));
    const auto t = h5::read_u32s(
        file_, schema::join(schema::kCheckpointMembrane, schema::name::kTriangles), {nt[0], 3});
    triangle.resize(nt[0]);
    for (std::size_t k = 0; k < nt[0]; ++k) {
      for (int j = 0; j < 3; ++j) {
        if (t[3 * k + j] >= vertex.size())
          fail(fmt::format("{} index out of range",
                           schema::join(schema::kCheckpointMembrane, schema::name::kTriangles)));
        triangle[k][j] = t[3 * k + j];
      }
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

bool GranbeamFile::membrane_frame(long frame, std::vector<Vec3>& vertex,
                                  std::vector<std::array<std::uint32_t, 3>>& triangle) const {
  vertex.clear(), triangle.clear();
  const std::string pos = schema::join(schema::kMembrane, schema::name::kPosition);
  if (!h5::exists(file_, pos + "/value") ||
      !h5::exists(file_, schema::join(schema::kMembrane, schema::name::kTriangles)))
    return false;
  const std::size_t k = frame_index(frame);
  try {
    const auto shape = h5::dataset_shape(file_, pos + "/value");
    if (shape.size() != 3 || shape[2] != 3) fail(pos + "/value is not [F][V][3]");
    if (shape[0] != frames_)
      fail(fmt::format("{}/value has {} frames, the grains {}", pos, shape[0], frames_));
    const auto t_m = h5::read_doubles(file_, pos + "/time", {frames_});
    const auto t_g = h5::read_doubles(
        file_, schema::grain_series(schema::name::kPosition, schema::name::kTime), {frames_});
    if (t_m[k] != t_g[k])
      fail(fmt::format("membrane frame {} is at t = {} s, the grains' at {} s", k, t_m[k], t_g[k]));
    vertex = to_vec3(frame_slab(pos + "/value", k, 3 * shape[1]));
    const auto nt =
        h5::dataset_shape(file_, schema::join(schema::kMembrane, schema::name::kTriangles));
    if (nt.size() != 2 || nt[1] != 3)
      fail(fmt::format("{} is not [T][3]",
                       schema::join(schema::kMembrane, schema::name::kTriangles)));
    const auto t =
        h5::read_u32s(file_, schema::join(schema::kMembrane, schema::name::kTriangles), {nt[0], 3});
    triangle.resize(nt[0]);
    for (std::size_t q = 0; q < nt[0]; ++q)
      for (int j = 0; j < 3; ++j) {
        if (t[3 * q + j] >= vertex.size())
          fail(fmt::format("{} index out of range",
                           schema::join(schema::kMembrane, schema::name::kTriangles)));
        triangle[q][j] = t[3 * q + j];
      }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& ex) {
    fail(ex.what());
  }
  return true;
}

InputProvenance input_provenance(const GranbeamFile& f) {
  return {f.path(), f.config_sha256(), f.git_describe(), f.status()};
}

std::string provenance_line(const InputProvenance& p) {
  return fmt::format("{} config_sha256={} git_describe={}{}", p.path, p.config_sha256,
                     p.git_describe,
                     p.status.empty() || p.status == "complete"
                         ? std::string()
                         : fmt::format(" status={} (partial: the frames so far)", p.status));
}

double optional_config_number(const GranbeamFile& f, const std::string& key) {
  try {
    return f.config_number(key);
  } catch (const InputError&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

double value_at_time(const Series& s, double t) {
  if (s.time.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::size_t best = 0;
  for (std::size_t k = 1; k < s.time.size(); ++k)
    if (std::abs(s.time[k] - t) < std::abs(s.time[best] - t)) best = k;
  return s.value[best];
}

}  // namespace granbeam::analysis
