#include "sim/io/trajectory_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "granbeam_git_version.hpp"
#include "sim/core/error.hpp"
#include "sim/io/schema.hpp"
#include "sim/io/xdmf.hpp"

namespace granbeam {

namespace {

// Creates every missing group of a slash-separated path below parent; returns the last one.
h5::Id ensure_groups(hid_t parent, const std::string& path) {
  h5::Id cur(H5Gopen2(parent, ".", H5P_DEFAULT));
  std::size_t start = 0;
  while (true) {
    const std::size_t slash = path.find('/', start);
    if (slash == std::string::npos) break;
    const std::string name = path.substr(start, slash - start);
    h5::Id next(H5Lexists(cur, name.c_str(), H5P_DEFAULT) > 0
                    ? H5Gopen2(cur, name.c_str(), H5P_DEFAULT)
                    : H5Gcreate2(cur, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    cur = std::move(next);
    start = slash + 1;
  }
  return cur;
}

std::string leaf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// /parameters/provenance: what made the file and what it cost.
void write_provenance(hid_t file, const Provenance& pv) {
  h5::Id params(H5Gopen2(file, schema::name::kParameters, H5P_DEFAULT));
  h5::Id g = h5::create_group(params, schema::name::kProvenance);
  h5::write_string_attribute(g, "git_describe", pv.git_describe);
  h5::write_string_attribute(g, "version", pv.version);
  h5::write_string_attribute(g, "config_sha256", pv.config_sha256);
  h5::write_string_attribute(g, "compiler", pv.compiler);
  h5::write_string_attribute(g, "hdf5_version", pv.hdf5_version);
  h5::write_string_attribute(g, "eigen_version", pv.eigen_version);
  h5::write_string_attribute(g, "command_line", pv.command_line);
  h5::write_string_attribute(g, "host", pv.host);
  h5::write_string_attribute(g, "slurm_job_id", pv.slurm_job_id);
  h5::write_string_attribute(g, "start_time", pv.start_time);
  h5::write_string_attribute(g, "end_time", pv.end_time);
  h5::write_int_attribute(g, "threads", pv.threads);
  h5::write_double_attribute(g, "wall_time", pv.wall_time);
  h5::write_double_attribute(g, "cpu_time", pv.cpu_time);
  h5::write_int_attribute(g, "steps", pv.steps);
  h5::write_int_attribute(g, "segments", pv.segments);
  h5::write_double_attribute(g, "particle_steps_per_second", pv.particle_steps_per_second);
}

// Durable before visible: fsync the closed file's data, then rename it over the final name.
void durable_rename(const std::string& tmp, const std::string& target) {
  if (const int fd = ::open(tmp.c_str(), O_RDONLY); fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec)
    throw std::runtime_error(
        fmt::format("{}: cannot rename from {}: {}", target, tmp, ec.message()));
}

}  // namespace

TrajectoryWriter::TrajectoryWriter(const std::string& path, const Simulation& sim,
                                   OutputOptions options)
    : path_(path), options_(std::move(options)) {
  const auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    throw InputError(fmt::format("{}: output folder '{}' does not exist", path, dir.string()));
  tmp_path_ = fmt::format("{}.tmp.{}", path, static_cast<long long>(getpid()));
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions with our message
  h5::Id fapl = h5::file_access_plist();
  file_ = h5::Id(H5Fcreate(tmp_path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl));
  if (!file_.valid()) throw InputError(fmt::format("{}: cannot create output file", tmp_path_));

  {  // /h5md
    h5::Id h5md = h5::create_group(file_, schema::name::kH5md);
    h5::write_int_array_attribute(h5md, "version", {1, 1});
    h5::Id author = h5::create_group(h5md, schema::name::kAuthor);
    h5::write_string_attribute(author, "name", "granbeam user");
    h5::Id creator = h5::create_group(h5md, schema::name::kCreator);
    h5::write_string_attribute(creator, "name", "granbeam");
    h5::write_string_attribute(creator, "version", GRANBEAM_GIT_DESCRIBE);
  }
  h5::Id particles = h5::create_group(file_, schema::name::kParticles);
  grains_ = h5::create_group(particles, schema::name::kGrains);
  {
    h5::Id box = h5::create_group(grains_, schema::name::kBox);
    h5::write_int_attribute(box, "dimension", 3);
    h5::write_string_array_attribute(box, "boundary", {"none", "none", "none"});
  }
  const ParticleArrays& p = sim.state().particles;
  const hsize_t n = p.size();
  particle_count_ = n;
  position_ = h5::TimeSeries(grains_, schema::name::kPosition, {n, 3}, "m");
  velocity_ = h5::TimeSeries(grains_, schema::name::kVelocity, {n, 3}, "m s-1");
  angular_velocity_ = h5::TimeSeries(grains_, schema::name::kAngularVelocity, {n, 3}, "rad s-1");
  if (options_.forces) {
    force_ = h5::TimeSeries(grains_, schema::name::kForce, {n, 3}, "N");
    torque_ = h5::TimeSeries(grains_, schema::name::kTorque, {n, 3}, "N m");
  }
  if (options_.radius_changes)
    radius_ = h5::TimeSeries(grains_, schema::name::kRadius, {n}, "m");
  else
    h5::write_doubles_checked(grains_, schema::name::kRadius, {n}, p.radius.data(), "m");
  h5::write_u32s_checked(grains_, schema::name::kId, {n}, p.id.data());
  h5::write_i32s_checked(grains_, schema::name::kSpecies, {n}, p.material.data());
  if (const MembraneState& m = sim.state().membrane; m.size() > 0) {
    // /particles/membrane: vertex frames plus the static mesh (triangles outward oriented).
    membrane_ = h5::create_group(particles, schema::name::kMembrane);
    const hsize_t nv = m.size();
    membrane_vertices_ = nv;
    membrane_triangles_ = m.triangle_count();
    membrane_position_ = h5::TimeSeries(membrane_, schema::name::kPosition, {nv, 3}, "m");
    membrane_velocity_ = h5::TimeSeries(membrane_, schema::name::kVelocity, {nv, 3}, "m s-1");
    h5::write_u32s_checked(membrane_, schema::name::kTriangles, {m.triangle_count(), 3},
                           m.triangles.data());
    h5::write_u32s_checked(membrane_, schema::name::kEdges, {m.edge_count(), 2}, m.edges.data());
    h5::write_u32s_checked(membrane_, schema::name::kFixed, {nv}, m.fixed.data());
    h5::write_doubles_checked(membrane_, schema::name::kMass, {nv}, m.mass.data(), "kg");
  }
  observables_ = h5::create_group(file_, schema::name::kObservables);

  h5::Id params = h5::create_group(file_, schema::name::kParameters);
  h5::write_string_dataset(params, schema::name::kConfigToml, options_.resolved_config);
  h5::write_string_dataset(params, schema::name::kConfigEffective, options_.effective_config);
  h5::write_string_attribute(params, "config_source", options_.config_source);
  h5::write_string_attribute(params, "stage", options_.stage);
  std::string effects;
  for (const auto& e : options_.effects) effects += (effects.empty() ? "" : " ") + e;
  h5::write_string_attribute(params, "effects", effects);
  h5::write_double_attribute(params, "dt", sim.state().dt);
  const auto& choice = sim.time_step();
  h5::write_string_attribute(params, "dt_limited_by",
                             choice.limiting.effect.empty()
                                 ? std::string("none")
                                 : choice.limiting.effect + ": " + choice.limiting.reason);
  h5::write_string_attribute(params, "dt_mode", choice.automatic ? "auto" : "user");
}

void TrajectoryWriter::close_objects() {
  // Datasets and groups before the file: a file closed while they are open stays open inside
  // the library, and after a failed write (a full disk) the library's exit handler then crashed
  // closing them.
  observable_series_.clear();
  position_ = {};
  velocity_ = {};
  angular_velocity_ = {};
  radius_ = {};
  force_ = {};
  torque_ = {};
  membrane_position_ = {};
  membrane_velocity_ = {};
  membrane_.reset();
  grains_.reset();
  observables_.reset();
}

TrajectoryWriter::~TrajectoryWriter() {
  if (!finished_) {
    close_objects();
    file_.reset();
    std::remove(tmp_path_.c_str());
  }
}

void TrajectoryWriter::write_frame(const Simulation& sim) {
  try {
    append_frame(sim);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(
        fmt::format("{}: cannot write frame {} to {}: {} (disk full or I/O error?)", path_, frames_,
                    tmp_path_, e.what()));
  }
}

void TrajectoryWriter::append_frame(const Simulation& sim) {
  const State& s = sim.state();
  const ParticleArrays& p = s.particles;
  auto vec_frame = [&](h5::TimeSeries& ts, const std::vector<Vec3>& v) {
    ts.append(s.step, s.time, reinterpret_cast<const double*>(v.data()));
  };
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  vec_frame(position_, p.position);
  vec_frame(velocity_, p.velocity);
  vec_frame(angular_velocity_, p.angular_velocity);
  if (options_.forces) {
    vec_frame(force_, p.force);
    vec_frame(torque_, p.torque);
  }
  if (options_.radius_changes) radius_.append(s.step, s.time, p.radius.data());
  if (s.membrane.size() > 0) {
    vec_frame(membrane_position_, s.membrane.position);
    vec_frame(membrane_velocity_, s.membrane.velocity);
  }
  for (const Observable& o : sim.observables()) {
    auto it = observable_series_.find(o.name);
    if (it == observable_series_.end()) {
      h5::Id parent = ensure_groups(observables_, o.name);
      std::vector<hsize_t> shape;
      if (o.value.size() > 1) shape.push_back(o.value.size());
      it = observable_series_.emplace(o.name, h5::TimeSeries(parent, leaf(o.name), shape, o.unit))
               .first;
    }
    it->second.append(s.step, s.time, o.value.data());
  }
  frame_times_.push_back(s.time);
  ++frames_;
}

std::string TrajectoryWriter::finish(const State& state, const CheckpointMeta& meta,
                                     const Provenance& pv, const std::string& final_path) {
  const std::string target = final_path.empty() ? path_ : final_path;
  try {
    write_checkpoint(file_, state, meta);
    write_provenance(file_, pv);
    close_objects();
    h5::check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush");
    if (H5Fclose(file_.get()) < 0) {
      (void)file_.release();
      throw std::runtime_error("HDF5 error: close");
    }
    (void)file_.release();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("{}: cannot write {}: {} (disk full or I/O error?)",
                                         target, tmp_path_, e.what()));
  }
  durable_rename(tmp_path_, target);
  finished_ = true;
  write_sidecar(target);
  return target;
}

void TrajectoryWriter::write_sidecar(const std::string& target) const {
  XdmfLayout layout;
  layout.h5_file = std::filesystem::path(target).filename().string();
  layout.particle_count = particle_count_;
  layout.times = frame_times_;
  layout.radius_changes = options_.radius_changes;
  layout.forces = options_.forces;
  layout.membrane_vertex_count = membrane_vertices_;
  layout.membrane_triangle_count = membrane_triangles_;
  write_xdmf_sidecar(target + ".xdmf", layout);
}

void TrajectoryWriter::write_copy(const State& state, const CheckpointMeta& meta,
                                  const Provenance& pv,
                                  const std::function<void(hid_t)>& before_close,
                                  const std::string& final_path) {
  const std::string tmp = fmt::format("{}.tmp.{}", final_path, static_cast<long long>(getpid()));
  try {
    h5::Id fapl = h5::file_access_plist();
    h5::Id copy(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl));
    if (!copy.valid()) throw std::runtime_error(fmt::format("{}: cannot create checkpoint", tmp));
    // The frames so far, object by object from the open output (H5Ocopy reads through the
    // library's caches, so the output needs no flush and stays as it is).
    for (const char* group : {schema::name::kH5md, schema::name::kParticles,
                              schema::name::kObservables, schema::name::kParameters})
      h5::check(H5Ocopy(file_, group, copy, group, H5P_DEFAULT, H5P_DEFAULT),
                fmt::format("copy /{} to {}", group, tmp));
    write_checkpoint(copy, state, meta);
    write_provenance(copy, pv);
    if (before_close) before_close(copy);
    h5::check(H5Fflush(copy, H5F_SCOPE_GLOBAL), "flush " + tmp);
    copy.reset();
    durable_rename(tmp, final_path);
  } catch (...) {
    std::remove(tmp.c_str());  // the previous checkpoint at final_path stays as it was
    throw;
  }
  write_sidecar(final_path);
}

}  // namespace granbeam
