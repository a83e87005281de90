#include "sim/io/checkpoint.hpp"

#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "sim/core/error.hpp"
#include "sim/core/file_checks.hpp"
#include "sim/io/hdf5_util.hpp"
#include "sim/io/schema.hpp"
#include "sim/io/sha256.hpp"

namespace granbeam {

namespace {

const double* flat(const std::vector<Vec3>& v) {
  return reinterpret_cast<const double*>(v.data());
}

std::vector<Vec3> to_vec3(const std::vector<double>& d) {
  std::vector<Vec3> out(d.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
  return out;
}

void write_history(hid_t parent, const std::string& name, const ContactHistory& h) {
  // Only live springs; keys identify the contact by stable ids (see pair_key).
  std::vector<unsigned long long> keys;
  std::vector<Vec3> springs;
  for (std::size_t k = 0; k < h.size(); ++k)
    if (h.spring[k] != Vec3{}) keys.push_back(h.key[k]), springs.push_back(h.spring[k]);
  h5::Id g = h5::create_group(parent, name);
  h5::write_u64s_checked(g, "key", {keys.size()}, keys.data());
  h5::write_doubles_checked(g, "spring", {springs.size(), 3}, flat(springs), "m");
}

// Every value finite, or throws naming the dataset and the first bad row.
void require_finite(const std::vector<Vec3>& v, const std::string& name) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!is_finite(v[k]))
      throw std::runtime_error(fmt::format("{} has a non-finite value in row {}", name, k));
}

// Pair keys (min id << 32 | max id, two distinct ids below n) and wall keys (a particle id below
// n), with finite springs.
void check_history(const ContactHistory& h, const std::string& name, std::size_t n, bool pairs) {
  for (std::size_t k = 0; k < h.size(); ++k) {
    const std::uint64_t key = h.key[k];
    const std::uint64_t lo = key >> 32, hi = key & 0xffffffffULL;
    const bool ok = pairs ? lo < hi && hi < n : lo == 0 && hi < n;
    if (!ok)
      throw std::runtime_error(fmt::format("{}/key[{}] = {} names no {} of the {} particles", name,
                                           k, key, pairs ? "pair" : "particle", n));
  }
  require_finite(h.spring, name + "/spring");
}

ContactHistory read_history(hid_t parent, const std::string& name) {
  ContactHistory h;
  const auto keys = h5::read_u64s(parent, name + "/key", {0});
  const auto springs = to_vec3(h5::read_doubles(parent, name + "/spring", {keys.size(), 3}));
  h.key.assign(keys.begin(), keys.end());
  h.spring = springs;
  return h;
}

template <class W>
void write_walls(hid_t parent, const std::string& name, const std::vector<W>& walls, bool plane) {
  h5::Id g = h5::create_group(parent, name);
  std::vector<Vec3> a, b, v, f, t;
  for (const W& w : walls) {
    a.push_back(w.point);
    if constexpr (requires { w.normal; })
      b.push_back(w.normal);
    else
      b.push_back(w.axis);
    v.push_back(w.velocity), f.push_back(w.force), t.push_back(w.travel);
  }
  const hsize_t n = walls.size();
  h5::write_doubles_checked(g, "point", {n, 3}, flat(a), "m");
  h5::write_doubles_checked(g, plane ? "normal" : "axis", {n, 3}, flat(b));
  h5::write_doubles_checked(g, "velocity", {n, 3}, flat(v), "m s-1");
  h5::write_doubles_checked(g, "force", {n, 3}, flat(f), "N");
  h5::write_doubles_checked(g, "travel", {n, 3}, flat(t), "m");
}

template <class W>
std::vector<W> read_walls(hid_t parent, const std::string& name, bool plane) {
  const auto n = h5::dataset_shape(parent, name + "/point");
  if (n.size() != 2) throw std::runtime_error(name + "/point has an unexpected shape");
  const auto a = to_vec3(h5::read_doubles(parent, name + "/point", {n[0], 3}));
  const auto b = to_vec3(h5::read_doubles(parent, name + (plane ? "/normal" : "/axis"), {n[0], 3}));
  const auto v = to_vec3(h5::read_doubles(parent, name + "/velocity", {n[0], 3}));
  const auto f = to_vec3(h5::read_doubles(parent, name + "/force", {n[0], 3}));
  const auto t = to_vec3(h5::read_doubles(parent, name + "/travel", {n[0], 3}));
  std::vector<W> out(n[0]);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].point = a[i];
    if constexpr (requires { out[i].normal; })
      out[i].normal = b[i];
    else
      out[i].axis = b[i];
    out[i].velocity = v[i], out[i].force = f[i], out[i].travel = t[i];
  }
  return out;
}

// The cylinders' run-time velocity changes (CylinderState::change), beside their walls datasets.
void write_velocity_changes(hid_t parent, const std::string& name,
                            const std::vector<CylinderState>& walls) {
  h5::Id g(H5Gopen2(parent, name.c_str(), H5P_DEFAULT));
  std::vector<Vec3> from, to, force;
  std::vector<double> window;
  for (const CylinderState& w : walls) {
    from.push_back(w.change.from), to.push_back(w.change.to), force.push_back(w.change.force);
    window.push_back(w.change.start), window.push_back(w.change.duration);
  }
  const hsize_t n = walls.size();
  h5::write_doubles_checked(g, "change_from", {n, 3}, flat(from), "m s-1");
  h5::write_doubles_checked(g, "change_to", {n, 3}, flat(to), "m s-1");
  h5::write_doubles_checked(g, "change_force", {n, 3}, flat(force), "N");
  h5::write_doubles_checked(g, "change_window", {n, 2}, window.data(), "s");
}

// Files written before the datasets existed have none: no change recorded.
void read_velocity_changes(hid_t file, const std::string& name, std::vector<CylinderState>& walls) {
  if (!h5::exists(file, name + "/change_window")) return;
  const hsize_t n = walls.size();
  const auto from = to_vec3(h5::read_doubles(file, name + "/change_from", {n, 3}));
  const auto to = to_vec3(h5::read_doubles(file, name + "/change_to", {n, 3}));
  const auto force = to_vec3(h5::read_doubles(file, name + "/change_force", {n, 3}));
  const auto window = h5::read_doubles(file, name + "/change_window", {n, 2});
  for (std::size_t i = 0; i < n; ++i) {
    VelocityChange& c = walls[i].change;
    c.from = from[i], c.to = to[i], c.force = force[i];
    c.start = window[2 * i], c.duration = window[2 * i + 1];
    if (!is_finite(c.from) || !is_finite(c.to) || !is_finite(c.force) || !std::isfinite(c.start) ||
        !std::isfinite(c.duration) || c.duration < 0.0)
      throw std::runtime_error(
          fmt::format("{}: velocity change {} is non-finite or has a negative duration", name, i));
  }
}

}  // namespace

void write_checkpoint(hid_t file, const State& s, const CheckpointMeta& meta) {
  h5::Id cp = h5::create_group(file, schema::name::kCheckpoint);
  h5::write_int_attribute(cp, "schema_version", kCheckpointSchemaVersion);
  h5::write_string_attribute(cp, "stage", meta.stage);
  h5::write_string_attribute(cp, "status", meta.status);
  h5::write_string_attribute(cp, "note", meta.note);
  h5::write_int_attribute(cp, "step", s.step);
  h5::write_double_attribute(cp, "time", s.time);
  h5::write_double_attribute(cp, "dt", s.dt);
  const ParticleArrays& p = s.particles;
  const hsize_t n = p.size();
  h5::write_int_attribute(cp, "particle_count", static_cast<long long>(n));
  {
    h5::Id g = h5::create_group(cp, schema::name::kParticles);
    h5::write_doubles_checked(g, "position", {n, 3}, flat(p.position), "m");
    h5::write_doubles_checked(g, "velocity", {n, 3}, flat(p.velocity), "m s-1");
    h5::write_doubles_checked(g, "angular_velocity", {n, 3}, flat(p.angular_velocity), "rad s-1");
    h5::write_doubles_checked(g, "force", {n, 3}, flat(p.force), "N");
    h5::write_doubles_checked(g, "torque", {n, 3}, flat(p.torque), "N m");
    h5::write_doubles_checked(g, "radius", {n}, p.radius.data(), "m");
    h5::write_doubles_checked(g, "mass", {n}, p.mass.data(), "kg");
    h5::write_doubles_checked(g, "inv_mass", {n}, p.inv_mass.data(), "kg-1");
    h5::write_doubles_checked(g, "inv_inertia", {n}, p.inv_inertia.data(), "kg-1 m-2");
    h5::write_u32s_checked(g, "id", {n}, p.id.data());
    h5::write_i32s_checked(g, "material", {n}, p.material.data());
  }
  {
    h5::Id g = h5::create_group(cp, schema::name::kContacts);
    write_history(g, schema::name::kPairs, s.pair_history);
    h5::Id pl = h5::create_group(g, schema::name::kPlanes);
    for (std::size_t w = 0; w < s.plane_history.size(); ++w)
      write_history(pl, std::to_string(w), s.plane_history[w]);
    h5::Id cy = h5::create_group(g, schema::name::kCylinders);
    for (std::size_t w = 0; w < s.cylinder_history.size(); ++w)
      write_history(cy, std::to_string(w), s.cylinder_history[w]);
  }
  {
    h5::Id g = h5::create_group(cp, schema::name::kWalls);
    write_walls(g, schema::name::kPlanes, s.planes, true);
    write_walls(g, schema::name::kCylinders, s.cylinders, false);
    write_velocity_changes(g, schema::name::kCylinders, s.cylinders);
  }
  if (const MembraneState& m = s.membrane; m.size() > 0) {
    h5::Id g = h5::create_group(cp, schema::name::kMembrane);
    const hsize_t nv = m.size(), ne = m.edge_count(), nt = m.triangle_count();
    const hsize_t nc = m.contact_particle.size();
    h5::write_doubles_checked(g, "position", {nv, 3}, flat(m.position), "m");
    h5::write_doubles_checked(g, "velocity", {nv, 3}, flat(m.velocity), "m s-1");
    h5::write_doubles_checked(g, "force", {nv, 3}, flat(m.force), "N");
    h5::write_doubles_checked(g, "mass", {nv}, m.mass.data(), "kg");
    h5::write_doubles_checked(g, "inv_mass", {nv}, m.inv_mass.data(), "kg-1");
    h5::write_u32s_checked(g, "fixed", {nv}, m.fixed.data());
    h5::write_u32s_checked(g, "triangles", {nt, 3}, m.triangles.data());
    h5::write_u32s_checked(g, "edges", {ne, 2}, m.edges.data());
    h5::write_doubles_checked(g, "rest_length", {ne}, m.rest_length.data(), "m");
    h5::write_doubles_checked(g, "stiffness", {ne}, m.stiffness.data(), "N m-1");
    h5::write_u32s_checked(g, "contact_particle", {nc}, m.contact_particle.data());
    h5::write_u32s_checked(g, "contact_triangle", {nc}, m.contact_triangle.data());
    h5::write_doubles_checked(g, "contact_point", {nc, 3}, flat(m.contact_point), "m");
    h5::write_doubles_checked(g, "contact_spring", {nc, 3}, flat(m.contact_spring), "m");
  }
  const std::array<unsigned long long, 4> rng{s.rng_state[0], s.rng_state[1], s.rng_state[2],
                                              s.rng_state[3]};
  h5::write_u64s_checked(cp, schema::name::kRngState, {4}, rng.data());
}

hid_t open_granbeam_file(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  require_regular_input(path, "input");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw InputError(fmt::format("{}: not a readable HDF5 file (truncated or corrupt?)", path));
  h5::Id fapl = h5::file_access_plist();
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  if (f < 0) throw InputError(fmt::format("{}: cannot open as HDF5 (truncated or corrupt?)", path));
  try {
    h5::Id creator(H5Gopen2(f, schema::kH5mdCreator, H5P_DEFAULT));
    if (!creator.valid() || h5::read_string_attribute(creator, "name") != "granbeam")
      throw std::runtime_error("x");
  } catch (const std::exception&) {
    H5Fclose(f);
    throw InputError(fmt::format("{}: not a granbeam file (no {} name = \"granbeam\")", path,
                                 schema::kH5mdCreator));
  }
  return f;
}

namespace {

// Each reader below throws std::runtime_error naming the dataset or attribute at fault;
// read_checkpoint prefixes the file's path.

// /checkpoint's attributes: stage, status, note, step, time, dt; returns the particle count.
hsize_t read_header(hid_t file, LoadedCheckpoint& out) {
  if (!h5::exists(file, schema::kCheckpoint))
    throw std::runtime_error(
        fmt::format("has no {} group (not a checkpoint)", schema::kCheckpoint));
  h5::Id cp(H5Gopen2(file, schema::kCheckpoint, H5P_DEFAULT));
  const long long version = h5::read_int_attribute(cp, "schema_version");
  if (version != kCheckpointSchemaVersion)
    throw std::runtime_error(fmt::format("checkpoint schema version {} (this build reads {})",
                                         version, kCheckpointSchemaVersion));
  out.meta.stage = h5::read_string_attribute(cp, "stage");
  out.meta.status = h5::read_string_attribute(cp, "status");
  out.meta.note = h5::read_string_attribute(cp, "note");
  State& s = out.state;
  s.step = h5::read_int_attribute(cp, "step");
  s.time = h5::read_double_attribute(cp, "time");
  s.dt = h5::read_double_attribute(cp, "dt");
  const long long n_attr = h5::read_int_attribute(cp, "particle_count");
  if (n_attr < 0 || n_attr > 0xffffffffLL || !(s.dt > 0.0) || !std::isfinite(s.dt) || s.step < 0 ||
      !std::isfinite(s.time) || s.time < 0.0)
    throw std::runtime_error("checkpoint attributes are implausible (corrupt?)");
  if (out.meta.status != "complete" && out.meta.status != "interrupted" &&
      out.meta.status != "postmortem")
    throw std::runtime_error(fmt::format("unknown checkpoint status '{}'", out.meta.status));
  return static_cast<hsize_t>(n_attr);
}

void read_particles(hid_t file, hsize_t n, ParticleArrays& p) {
  const std::string g = std::string(schema::kCheckpointParticles) + "/";
  p.position = to_vec3(h5::read_doubles(file, g + "position", {n, 3}));
  p.velocity = to_vec3(h5::read_doubles(file, g + "velocity", {n, 3}));
  p.angular_velocity = to_vec3(h5::read_doubles(file, g + "angular_velocity", {n, 3}));
  p.force = to_vec3(h5::read_doubles(file, g + "force", {n, 3}));
  p.torque = to_vec3(h5::read_doubles(file, g + "torque", {n, 3}));
  p.radius = h5::read_doubles(file, g + "radius", {n});
  p.mass = h5::read_doubles(file, g + "mass", {n});
  p.inv_mass = h5::read_doubles(file, g + "inv_mass", {n});
  p.inv_inertia = h5::read_doubles(file, g + "inv_inertia", {n});
  p.id = h5::read_u32s(file, g + "id", {n});
  const auto mat = h5::read_i32s(file, g + "material", {n});
  p.material.assign(mat.begin(), mat.end());
  require_finite(p.position, g + "position");
  require_finite(p.velocity, g + "velocity");
  require_finite(p.angular_velocity, g + "angular_velocity");
  require_finite(p.force, g + "force");
  require_finite(p.torque, g + "torque");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(p.radius[i] > 0.0) || !(p.mass[i] > 0.0) || p.material[i] < 0 ||
        !std::isfinite(p.radius[i]) || !std::isfinite(p.mass[i]))
      throw std::runtime_error(fmt::format("particle {} has a non-positive radius or mass", i));
    if (!(p.inv_mass[i] > 0.0 && std::isfinite(p.inv_mass[i])) ||
        !(p.inv_inertia[i] > 0.0 && std::isfinite(p.inv_inertia[i])))
      throw std::runtime_error(
          fmt::format("particle {} has a non-positive or non-finite inv_mass or inv_inertia", i));
    // Particles are stored in stable-id order: row i holds id i (contacts index by id).
    if (p.id[i] != i)
      throw std::runtime_error(
          fmt::format("{}id[{}] = {}: ids must be 0 .. {} in row order", g, i, p.id[i], n - 1));
  }
}

// The grain-pair springs and each wall's, then the walls' states.
void read_contacts_and_walls(hid_t file, hsize_t n, State& s) {
  s.pair_history = read_history(file, schema::kPairHistory);
  check_history(s.pair_history, schema::kPairHistory, n, true);
  auto count_groups = [&](const std::string& path) {
    h5::Id grp(H5Gopen2(file, path.c_str(), H5P_DEFAULT));
    H5G_info_t info{};
    if (!grp.valid() || H5Gget_info(grp, &info) < 0) throw std::runtime_error(path + " is missing");
    return static_cast<std::size_t>(info.nlinks);
  };
  for (std::size_t w = 0, nw = count_groups(schema::kPlaneHistory); w < nw; ++w)
    s.plane_history.push_back(read_history(file, schema::wall_history(schema::kPlaneHistory, w)));
  for (std::size_t w = 0, nw = count_groups(schema::kCylinderHistory); w < nw; ++w)
    s.cylinder_history.push_back(
        read_history(file, schema::wall_history(schema::kCylinderHistory, w)));
  for (std::size_t w = 0; w < s.plane_history.size(); ++w)
    check_history(s.plane_history[w], schema::wall_history(schema::kPlaneHistory, w), n, false);
  for (std::size_t w = 0; w < s.cylinder_history.size(); ++w)
    check_history(s.cylinder_history[w], schema::wall_history(schema::kCylinderHistory, w), n,
                  false);
  s.planes = read_walls<PlaneState>(file, schema::kPlanes, true);
  s.cylinders = read_walls<CylinderState>(file, schema::kCylinders, false);
  read_velocity_changes(file, schema::kCylinders, s.cylinders);
  for (const PlaneState& w : s.planes)
    if (!is_finite(w.point) || !is_finite(w.normal) || !is_finite(w.velocity) ||
        !is_finite(w.force) || !is_finite(w.travel))
      throw std::runtime_error(fmt::format("{} has a non-finite value", schema::kPlanes));
  for (const CylinderState& w : s.cylinders)
    if (!is_finite(w.point) || !is_finite(w.axis) || !is_finite(w.velocity) ||
        !is_finite(w.force) || !is_finite(w.travel))
      throw std::runtime_error(fmt::format("{} has a non-finite value", schema::kCylinders));
}

// The values a membrane vertex, edge and grain-membrane contact must have to be stepped.
void check_membrane(const MembraneState& m, const std::string& mg, hsize_t n) {
  const std::size_t nv = m.position.size(), ne = m.edges.size() / 2;
  for (std::uint32_t v : m.triangles)
    if (v >= nv) throw std::runtime_error(fmt::format("{}triangles index out of range", mg));
  for (std::uint32_t v : m.edges)
    if (v >= nv) throw std::runtime_error(fmt::format("{}edges index out of range", mg));
  require_finite(m.position, mg + "position");
  require_finite(m.velocity, mg + "velocity");
  require_finite(m.force, mg + "force");
  require_finite(m.contact_point, mg + "contact_point");
  require_finite(m.contact_spring, mg + "contact_spring");
  for (std::size_t k = 0; k < nv; ++k)
    if (!(m.mass[k] > 0.0 && std::isfinite(m.mass[k])) || !std::isfinite(m.inv_mass[k]) ||
        m.inv_mass[k] < 0.0 || m.fixed[k] > 1)
      throw std::runtime_error(fmt::format(
          "{}: vertex {} has a non-positive mass, a bad inv_mass or a fixed flag not 0/1", mg, k));
  for (std::size_t e = 0; e < ne; ++e)
    if (!(m.rest_length[e] > 0.0 && std::isfinite(m.rest_length[e])) ||
        !(m.stiffness[e] >= 0.0 && std::isfinite(m.stiffness[e])))
      throw std::runtime_error(
          fmt::format("{}: edge {} has a bad rest_length or stiffness", mg, e));
  // Contacts are ordered by particle id; the particle and triangle must exist.
  for (std::size_t c = 0; c < m.contact_particle.size(); ++c) {
    if (m.contact_particle[c] >= n || (c > 0 && m.contact_particle[c] < m.contact_particle[c - 1]))
      throw std::runtime_error(
          fmt::format("{}contact_particle[{}] = {} names no particle of {} (or is out of id order)",
                      mg, c, m.contact_particle[c], n));
    if (m.contact_triangle[c] >= m.triangle_count())
      throw std::runtime_error(fmt::format("{}contact_triangle[{}] = {} names no triangle of {}",
                                           mg, c, m.contact_triangle[c], m.triangle_count()));
  }
}

// /checkpoint/membrane, when the state has one.
void read_membrane_state(hid_t file, hsize_t n, MembraneState& m) {
  if (!h5::exists(file, schema::kCheckpointMembrane)) return;
  const std::string mg = std::string(schema::kCheckpointMembrane) + "/";
  const auto nv = h5::dataset_shape(file, mg + "position");
  const auto ne = h5::dataset_shape(file, mg + "edges");
  const auto nt = h5::dataset_shape(file, mg + "triangles");
  const auto nc = h5::dataset_shape(file, mg + "contact_particle");
  if (nv.size() != 2 || ne.size() != 2 || nt.size() != 2 || nc.size() != 1)
    throw std::runtime_error(
        fmt::format("{} has datasets of unexpected shape", schema::kCheckpointMembrane));
  m.position = to_vec3(h5::read_doubles(file, mg + "position", {nv[0], 3}));
  m.velocity = to_vec3(h5::read_doubles(file, mg + "velocity", {nv[0], 3}));
  m.force = to_vec3(h5::read_doubles(file, mg + "force", {nv[0], 3}));
  m.mass = h5::read_doubles(file, mg + "mass", {nv[0]});
  m.inv_mass = h5::read_doubles(file, mg + "inv_mass", {nv[0]});
  m.fixed = h5::read_u32s(file, mg + "fixed", {nv[0]});
  m.triangles = h5::read_u32s(file, mg + "triangles", {nt[0], 3});
  m.edges = h5::read_u32s(file, mg + "edges", {ne[0], 2});
  m.rest_length = h5::read_doubles(file, mg + "rest_length", {ne[0]});
  m.stiffness = h5::read_doubles(file, mg + "stiffness", {ne[0]});
  m.contact_particle = h5::read_u32s(file, mg + "contact_particle", {nc[0]});
  m.contact_triangle = h5::read_u32s(file, mg + "contact_triangle", {nc[0]});
  m.contact_point = to_vec3(h5::read_doubles(file, mg + "contact_point", {nc[0], 3}));
  m.contact_spring = to_vec3(h5::read_doubles(file, mg + "contact_spring", {nc[0], 3}));
  check_membrane(m, mg, n);
}

// The RNG state, the stored scene and its source, and the cost so far; the scene must be the
// text its hash was taken of.
void read_scene_and_cost(hid_t file, LoadedCheckpoint& out) {
  const auto rng = h5::read_u64s(file, schema::kRngState, {4});
  for (int i = 0; i < 4; ++i) out.state.rng_state[i] = rng[i];
  out.config_toml = h5::read_string_dataset(file, schema::kConfigToml);
  h5::Id params(H5Gopen2(file, schema::kParameters, H5P_DEFAULT));
  out.config_source = h5::read_string_attribute(params, "config_source");
  if (h5::exists(file, schema::kProvenance)) {
    h5::Id prov(H5Gopen2(file, schema::kProvenance, H5P_DEFAULT));
    out.config_sha256 = h5::read_string_attribute(prov, "config_sha256");
    // Files written before the cost covered all segments have no "segments": they count as one.
    if (h5::has_attribute(prov, "wall_time"))
      out.cost.wall_time = h5::read_double_attribute(prov, "wall_time");
    if (h5::has_attribute(prov, "cpu_time"))
      out.cost.cpu_time = h5::read_double_attribute(prov, "cpu_time");
    if (h5::has_attribute(prov, "steps")) out.cost.steps = h5::read_int_attribute(prov, "steps");
    if (h5::has_attribute(prov, "segments"))
      out.cost.segments = static_cast<int>(h5::read_int_attribute(prov, "segments"));
  }
  // The stored scene is what --resume rebuilds: it must be the text its hash was taken of.
  if (out.config_sha256.empty())
    throw std::runtime_error(fmt::format("{} has no config_sha256", schema::kProvenance));
  if (sha256_hex(out.config_toml) != out.config_sha256)
    throw std::runtime_error(fmt::format("{} does not match its SHA-256 in {} (damaged or edited)",
                                         schema::kConfigToml, schema::kProvenance));
}

}  // namespace

LoadedCheckpoint read_checkpoint(const std::string& path) {
  h5::Id file(open_granbeam_file(path));
  LoadedCheckpoint out;
  try {
    const hsize_t n = read_header(file, out);
    read_particles(file, n, out.state.particles);
    read_contacts_and_walls(file, n, out.state);
    read_membrane_state(file, n, out.state.membrane);
    read_scene_and_cost(file, out);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
  return out;
}

}  // namespace granbeam
