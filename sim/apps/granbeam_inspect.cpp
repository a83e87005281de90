// granbeam-inspect: a readable (or --json) summary of any granbeam HDF5 file.
#include <hdf5.h>

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>
#include <CLI/CLI.hpp>

#include "sim/core/command_line.hpp"
#include "sim/core/error.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/hdf5_util.hpp"
#include "sim/io/schema.hpp"
#include "sim/io/xdmf.hpp"
#include "sim/neighbors/neighbor_list.hpp"

using namespace granbeam;

namespace {

std::string json_escape(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        o += "\\\"";
        break;
      case '\\':
        o += "\\\\";
        break;
      case '\n':
        o += "\\n";
        break;
      case '\t':
        o += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
          o += fmt::format("\\u{:04x}", c);
        else
          o += c;
    }
  }
  return o + "\"";
}

std::string json_number(double v) {
  return std::isfinite(v) ? fmt::format("{:.17g}", v) : "null";
}

struct DatasetInfo {
  std::string path;
  std::vector<hsize_t> shape;
};

struct Visit {
  std::vector<DatasetInfo> datasets;
  std::string error;  // the first dataset that could not be read in full
};

// Reads every element of a dataset, a block of rows at a time, so that the library checks each
// chunk's Fletcher-32 checksum: a listing of a damaged file must not look complete.
bool read_through(hid_t obj, const char* name) {
  h5::Id ds(H5Dopen2(obj, name, H5P_DEFAULT));
  if (!ds.valid()) return false;
  h5::Id type(H5Dget_type(ds));
  h5::Id space(H5Dget_space(ds));
  if (!type.valid() || !space.valid()) return false;
  const int nd = H5Sget_simple_extent_ndims(space);
  if (nd < 0) return false;
  std::vector<hsize_t> dims(static_cast<std::size_t>(nd));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  const std::size_t elem = H5Tget_size(type);
  if (nd == 0) {
    std::vector<char> buf(elem);
    return H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) >= 0;
  }
  hsize_t row = elem;
  for (int d = 1; d < nd; ++d) row *= dims[static_cast<std::size_t>(d)];
  if (dims[0] == 0 || row == 0) return true;
  const hsize_t block = std::max<hsize_t>(1, (hsize_t{64} << 20) / row);
  std::vector<char> buf(static_cast<std::size_t>(std::min(block, dims[0]) * row));
  for (hsize_t first = 0; first < dims[0]; first += block) {
    std::vector<hsize_t> start(dims.size(), 0), count = dims;
    start[0] = first;
    count[0] = std::min(block, dims[0] - first);
    h5::Id fspace(H5Dget_space(ds));
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
    h5::Id mspace(H5Screate_simple(nd, count.data(), nullptr));
    if (H5Dread(ds, type, mspace, fspace, H5P_DEFAULT, buf.data()) < 0) return false;
  }
  return true;
}

herr_t visit(hid_t obj, const char* name, const H5O_info_t* info, void* data) {
  if (info->type != H5O_TYPE_DATASET) return 0;
  auto* out = static_cast<Visit*>(data);
  DatasetInfo d{std::string("/") + name, {}};
  try {
    d.shape = h5::dataset_shape(obj, name);
  } catch (const std::exception&) {
  }
  if (!read_through(obj, name)) {
    out->error = d.path;
    return -1;  // stops the visit
  }
  out->datasets.push_back(d);
  return 0;
}

// The sidecar the writer would write for the frames in `path` (TrajectoryWriter::write_sidecar):
// the layout read back from the datasets.
int rewrite_sidecar(const std::string& path) {
  h5::Id f(open_granbeam_file(path));
  const std::string pos = schema::join(schema::kGrains, "position/");
  if (!h5::exists(f, pos + "value"))
    throw InputError(
        fmt::format("{}: has no grain frames ({}value): no sidecar to write", path, pos));
  XdmfLayout layout;
  layout.h5_file = std::filesystem::path(path).filename().string();
  const auto shape = h5::dataset_shape(f, pos + "value");
  if (shape.size() != 3) throw InputError(fmt::format("{}: {}value is not [F][N][3]", path, pos));
  layout.particle_count = shape[1];
  layout.times = h5::read_doubles(f, pos + "time", {shape[0]});
  layout.radius_changes = h5::exists(f, schema::grain_series(schema::name::kRadius));
  layout.forces = h5::exists(f, schema::grain_series(schema::name::kForce));
  if (h5::exists(f, schema::membrane_series(schema::name::kPosition))) {
    layout.membrane_vertex_count =
        h5::dataset_shape(f, schema::membrane_series(schema::name::kPosition)).at(1);
    layout.membrane_triangle_count =
        h5::dataset_shape(f, schema::join(schema::kMembrane, schema::name::kTriangles)).at(0);
  }
  write_xdmf_sidecar(path + ".xdmf", layout);
  std::printf("wrote %s.xdmf (%zu frames, %zu grains%s)\n", path.c_str(), layout.times.size(),
              layout.particle_count, layout.membrane_vertex_count ? ", membrane" : "");
  return 0;
}

// What the summary shows of one file.
struct Summary {
  std::string path;
  const LoadedCheckpoint* cp = nullptr;
  double ke = 0.0, z = 0.0, phi = std::nan("");
  std::size_t contacts = 0;
  std::map<std::string, std::string> prov;
  std::string effects, dt_limited_by;
  std::vector<std::string> effect_list, materials;
  std::vector<DatasetInfo> datasets;
};

// Kinetic energy, coordination (particle-particle contacts with overlap > 0), and the volume
// fraction inside an axis-aligned box of planes, when the walls form one.
void measure_state(const State& s, Summary& out) {
  const ParticleArrays& p = s.particles;
  const std::size_t n = p.size();
  double v_grains = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    out.ke += 0.5 * p.mass[i] * norm2(p.velocity[i]) +
              0.5 * norm2(p.angular_velocity[i]) / p.inv_inertia[i];
    v_grains += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
  }
  NeighborList nl(0.0);
  nl.build(p);
  for (std::size_t k = 0; k < nl.pair_count(); ++k) {
    const auto i = nl.owner()[k], j = nl.partner()[k];
    if (norm(p.position[i] - p.position[j]) < p.radius[i] + p.radius[j]) ++out.contacts;
  }
  out.z = n ? 2.0 * static_cast<double>(out.contacts) / static_cast<double>(n) : 0.0;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool has_lo[3] = {false, false, false}, has_hi[3] = {false, false, false};
  for (const PlaneState& w : s.planes)
    for (int a = 0; a < 3; ++a) {
      if (std::abs(w.normal[a]) > 1.0 - 1e-12) {
        if (w.normal[a] > 0)
          lo[a] = w.point[a], has_lo[a] = true;
        else
          hi[a] = w.point[a], has_hi[a] = true;
      }
    }
  if (has_lo[0] && has_lo[1] && has_lo[2] && has_hi[0] && has_hi[1] && has_hi[2])
    out.phi = v_grains / ((hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]));
}

// Attributes of /parameters and its provenance, the scene's materials, and every dataset (each
// read through, so that a damaged one is reported instead of listed).
void read_file_summary(const std::string& path, const LoadedCheckpoint& cp, Summary& out) {
  h5::Id file(open_granbeam_file(path));
  {
    h5::Id params(H5Gopen2(file, schema::kParameters, H5P_DEFAULT));
    if (h5::has_attribute(params, "effects"))
      out.effects = h5::read_string_attribute(params, "effects");
    if (h5::has_attribute(params, "dt_limited_by"))
      out.dt_limited_by = h5::read_string_attribute(params, "dt_limited_by");
    if (h5::exists(file, schema::kProvenance)) {
      h5::Id g(H5Gopen2(file, schema::kProvenance, H5P_DEFAULT));
      for (const char* k :
           {"git_describe", "version", "config_sha256", "compiler", "hdf5_version", "eigen_version",
            "command_line", "host", "slurm_job_id", "start_time", "end_time"})
        if (h5::has_attribute(g, k)) out.prov[k] = h5::read_string_attribute(g, k);
      for (const char* k : {"wall_time", "cpu_time", "particle_steps_per_second"})
        if (h5::has_attribute(g, k)) out.prov[k] = json_number(h5::read_double_attribute(g, k));
      for (const char* k : {"threads", "steps", "segments"})
        if (h5::has_attribute(g, k)) out.prov[k] = std::to_string(h5::read_int_attribute(g, k));
    }
  }
  try {
    const toml::table t = toml::parse(cp.config_toml);
    if (const toml::table* m = t["materials"].as_table())
      for (const auto& [k, v] : *m) out.materials.emplace_back(k.str());
  } catch (const std::exception&) {
  }
  Visit visited;
  if (H5Ovisit(file, H5_INDEX_NAME, H5_ITER_INC, visit, &visited) < 0)
    throw InputError(
        visited.error.empty()
            ? fmt::format("{}: cannot list the objects of the file (damaged or truncated?)", path)
            : fmt::format("{}: dataset {} cannot be read in full (checksum or format: the file "
                          "is damaged)",
                          path, visited.error));
  out.datasets = std::move(visited.datasets);
  std::istringstream es(out.effects);
  for (std::string e; es >> e;) out.effect_list.push_back(e);
}

void print_json(const Summary& m) {
  const LoadedCheckpoint& cp = *m.cp;
  const State& s = cp.state;
  auto is_numeric = [](const std::string& k) {
    return k == "wall_time" || k == "cpu_time" || k == "particle_steps_per_second" ||
           k == "threads" || k == "steps" || k == "segments";
  };
  std::string o = "{";
  auto kv = [&](const std::string& k, const std::string& v) {
    o += (o.size() > 1 ? "," : "") + json_escape(k) + ":" + v;
  };
  auto list = [&](const std::vector<std::string>& v) {
    std::string r = "[";
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i) r += ',';
      r += json_escape(v[i]);
    }
    return r + "]";
  };
  kv("file", json_escape(m.path));
  kv("stage", json_escape(cp.meta.stage));
  kv("status", json_escape(cp.meta.status));
  kv("note", json_escape(cp.meta.note));
  kv("time", json_number(s.time));
  kv("step", std::to_string(s.step));
  kv("dt", json_number(s.dt));
  kv("dt_limited_by", json_escape(m.dt_limited_by));
  kv("particle_count", std::to_string(s.particles.size()));
  kv("membrane_vertex_count", std::to_string(s.membrane.size()));
  kv("membrane_triangle_count", std::to_string(s.membrane.triangle_count()));
  kv("plane_count", std::to_string(s.planes.size()));
  kv("cylinder_count", std::to_string(s.cylinders.size()));
  kv("volume_fraction", json_number(m.phi));
  kv("coordination_number", json_number(m.z));
  kv("kinetic_energy", json_number(m.ke));
  kv("effects", list(m.effect_list));
  kv("materials", list(m.materials));
  std::string pj = "{";
  for (const auto& [k, v] : m.prov) {
    if (pj.size() > 1) pj += ',';
    pj += json_escape(k) + ":" + (is_numeric(k) ? v : json_escape(v));
  }
  kv("provenance", pj + "}");
  std::string dj = "[";
  for (std::size_t i = 0; i < m.datasets.size(); ++i) {
    std::string shape = "[";
    for (std::size_t d = 0; d < m.datasets[i].shape.size(); ++d) {
      if (d) shape += ',';
      shape += std::to_string(m.datasets[i].shape[d]);
    }
    if (i) dj += ',';
    dj += fmt::format("{{\"path\":{},\"shape\":{}]}}", json_escape(m.datasets[i].path), shape);
  }
  kv("datasets", dj + "]");
  std::printf("%s}\n", o.c_str());
}

void print_text(const Summary& m) {
  const LoadedCheckpoint& cp = *m.cp;
  const State& s = cp.state;
  std::printf("%s\n", m.path.c_str());
  std::printf("  stage          %s (%s)%s\n", cp.meta.stage.c_str(), cp.meta.status.c_str(),
              cp.meta.note.empty() ? "" : (" - " + cp.meta.note).c_str());
  std::printf("  time / step    %.9g s / %lld   (dt = %.6g s; %s)\n", s.time,
              static_cast<long long>(s.step), s.dt, m.dt_limited_by.c_str());
  std::printf(
      "  particles      %zu, membrane vertices %zu (triangles %zu), planes %zu, cylinders %zu\n",
      s.particles.size(), s.membrane.size(), s.membrane.triangle_count(), s.planes.size(),
      s.cylinders.size());
  if (std::isfinite(m.phi)) std::printf("  volume frac.   %.6f (box of planes)\n", m.phi);
  std::printf("  coordination   z = %.4f (%zu particle contacts)\n", m.z, m.contacts);
  std::printf("  kinetic energy %.6g J\n", m.ke);
  std::printf("  effects        %s\n", m.effects.c_str());
  std::string mats;
  for (const auto& mat : m.materials) mats += (mats.empty() ? "" : ", ") + mat;
  std::printf("  materials      %s\n", mats.c_str());
  std::printf("  provenance\n");
  for (const auto& [k, v] : m.prov) std::printf("    %-26s %s\n", k.c_str(), v.c_str());
  std::printf("  datasets\n");
  for (const auto& d : m.datasets) {
    std::string shape;
    for (std::size_t i = 0; i < d.shape.size(); ++i)
      shape += (i ? " x " : "") + std::to_string(d.shape[i]);
    std::printf("    %-52s [%s]\n", d.path.c_str(), shape.c_str());
  }
}

int inspect(int argc, char** argv) {
  CLI::App app{"granbeam-inspect: summary of a granbeam checkpoint or output file"};
  app.option_defaults()->always_capture_default();
  app.footer("Checkpoint format: docs/checkpoint-format.md");
  std::string path;
  bool json = false;
  app.add_option("file", path, "HDF5 file written by a granbeam executable")->required();
  app.add_flag("--json", json, "print one JSON object (keys in docs/checkpoint-format.md)");
  bool write_xdmf = false;
  app.add_flag("--write-xdmf", write_xdmf,
               "(re)write the file's ParaView sidecar <file>.xdmf from its frames, in the "
               "current layout (for files written by earlier builds)");
  if (const std::optional<int> stop = parse_command_line(app, argc, argv, "granbeam-inspect"))
    return *stop;
  const LoadedCheckpoint cp = read_checkpoint(path);
  if (write_xdmf) return rewrite_sidecar(path);
  Summary summary;
  summary.path = path;
  summary.cp = &cp;
  measure_state(cp.state, summary);
  read_file_summary(path, cp, summary);
  if (json)
    print_json(summary);
  else
    print_text(summary);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return inspect(argc, argv);
  } catch (const InputError& e) {
    print_error("granbeam-inspect", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granbeam-inspect: error: %s\n", e.what());
    return 1;
  }
}
