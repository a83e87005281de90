#pragma once
// Runs the project's executables from tests and compares checkpoints bit for bit.
#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <hdf5.h>

#include "sim/io/checkpoint.hpp"

namespace granbeam::test_support {

// Shape of a dataset, or {} when it is missing.
inline std::vector<hsize_t> dims(hid_t file, const std::string& path) {
  hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (ds < 0) return {};
  hid_t sp = H5Dget_space(ds);
  std::vector<hsize_t> d(static_cast<std::size_t>(H5Sget_simple_extent_ndims(sp)));
  H5Sget_simple_extent_dims(sp, d.data(), nullptr);
  H5Sclose(sp);
  H5Dclose(ds);
  return d;
}

inline std::string exe(const std::string& name) {
  return std::string(GRANBEAM_BIN_DIR) + "/" + name;
}

struct CommandResult {
  int code = -1;
  std::string output;  // stdout and stderr
};

inline CommandResult run_command(const std::string& cmd) {
  static int counter = 0;
  const auto log =
      std::filesystem::temp_directory_path() /
      ("granbeam_cmd_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".log");
  const int rc = std::system((cmd + " > " + log.string() + " 2>&1").c_str());
  CommandResult r;
  r.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream in(log);
  r.output.assign(std::istreambuf_iterator<char>(in), {});
  std::filesystem::remove(log);
  return r;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Empty string when the two states are bit-identical, else the first differing quantity.
inline std::string state_difference(const State& a, const State& b) {
  const ParticleArrays &p = a.particles, &q = b.particles;
  if (a.step != b.step) return "step";
  if (std::memcmp(&a.time, &b.time, sizeof(double)) != 0) return "time";
  if (!same_bits(p.position, q.position)) return "position";
  if (!same_bits(p.velocity, q.velocity)) return "velocity";
  if (!same_bits(p.angular_velocity, q.angular_velocity)) return "angular_velocity";
  if (!same_bits(p.force, q.force)) return "force";
  if (!same_bits(p.torque, q.torque)) return "torque";
  if (!same_bits(p.radius, q.radius)) return "radius";
  if (!same_bits(a.pair_history.key, b.pair_history.key)) return "pair history keys";
  if (!same_bits(a.pair_history.spring, b.pair_history.spring)) return "pair springs";
  for (std::size_t w = 0; w < a.plane_history.size(); ++w)
    if (!same_bits(a.plane_history[w].spring, b.plane_history[w].spring)) return "plane springs";
  // Wall state; `travel` is neighbour-list bookkeeping (reset by the rebuild after a restart).
  auto same = [](const Vec3& u, const Vec3& v) { return std::memcmp(&u, &v, sizeof(Vec3)) == 0; };
  for (std::size_t w = 0; w < a.planes.size(); ++w) {
    const PlaneState &u = a.planes[w], &v = b.planes[w];
    if (!same(u.point, v.point) || !same(u.normal, v.normal) || !same(u.velocity, v.velocity) ||
        !same(u.force, v.force))
      return "plane state";
  }
  for (std::size_t w = 0; w < a.cylinders.size(); ++w) {
    const CylinderState &u = a.cylinders[w], &v = b.cylinders[w];
    if (!same(u.point, v.point) || !same(u.axis, v.axis) || !same(u.velocity, v.velocity) ||
        !same(u.force, v.force))
      return "cylinder state";
    const VelocityChange &c = u.change, &d = v.change;
    if (!same(c.from, d.from) || !same(c.to, d.to) || !same(c.force, d.force) ||
        std::memcmp(&c.start, &d.start, sizeof(double)) != 0 ||
        std::memcmp(&c.duration, &d.duration, sizeof(double)) != 0)
      return "cylinder velocity change";
  }
  const MembraneState &m = a.membrane, &o = b.membrane;
  if (!same_bits(m.position, o.position)) return "membrane position";
  if (!same_bits(m.velocity, o.velocity)) return "membrane velocity";
  if (!same_bits(m.force, o.force)) return "membrane force";
  if (!same_bits(m.contact_particle, o.contact_particle)) return "membrane contacts";
  if (!same_bits(m.contact_spring, o.contact_spring)) return "membrane springs";
  return "";
}

}  // namespace granbeam::test_support
