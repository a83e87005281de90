#pragma once
// Synthetic granbeam files with known contents for the granbeam-analyze end-to-end tests, and a
// reader of the .dat tables it writes.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sim/core/vec3.hpp"
#include "sim/io/hdf5_util.hpp"
#include "tests/cli.hpp"
#include "tests/common.hpp"

namespace granbeam::test_support {

namespace fs = std::filesystem;

inline fs::path scratch() {
  const fs::path d = scratch("analyze");
  fs::create_directories(d);
  return d;
}

struct Synthetic {
  std::vector<double> epsilon, sigma;     // observables (may be empty)
  std::vector<std::vector<Vec3>> frames;  // positions per frame (may be empty)
  std::vector<double> radius;
  // Membrane vertices per frame (none, or one per grain frame) and its triangles.
  std::vector<std::vector<Vec3>> membrane_frames;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::string config_effective = "materials.grain.friction = 0.3\n";
  std::string sha = "0123abcd";
  // Further scalar observables (same samples as epsilon), e.g. loading_direction.
  std::map<std::string, std::vector<double>> observables;
  double observable_dt = 0.01, frame_dt = 2.5;  // s between samples / frames
  std::string config_toml;                      // stored as /parameters/config_toml when set
  std::map<std::string, double> provenance;     // numeric /parameters/provenance attributes
};

// One contact snapshot of /contacts/grains (the bend stage's layout).
struct SnapshotRows {
  long long step = 0, frame = 0;
  double time = 0, epsilon = 0, sigma = 0;
  std::vector<std::array<long long, 2>> pair;
  std::vector<double> normal_force, tangential_force, coulomb_ratio;
};

// Writes /contacts/grains with step, time, frame, epsilon, sigma, offset, pair, normal_force,
// tangential_force, coulomb_ratio, normal (all +z) and overlap (1e-6 m), attribute mu.
inline void write_contacts(const fs::path& path, double mu, const std::vector<SnapshotRows>& s) {
  h5::Id fapl = h5::file_access_plist();
  h5::Id f(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl));
  h5::Id c = h5::create_group(f, "contacts");
  h5::Id g = h5::create_group(c, "grains");
  h5::write_double_attribute(g, "mu", mu);
  auto i64 = [&](const char* name, const std::vector<long long>& v, std::vector<hsize_t> shape) {
    h5::Id sp(H5Screate_simple(int(shape.size()), shape.data(), nullptr));
    h5::Id ds(H5Dcreate2(g, name, H5T_STD_I64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!v.empty()) H5Dwrite(ds, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  };
  auto f64 = [&](const char* name, const std::vector<double>& v, std::vector<hsize_t> shape) {
    h5::write_doubles(g, name, shape, v.data());
  };
  std::vector<long long> step, frame, offset{0}, pair;
  std::vector<double> time, eps, sig, fn, ft, q, normal, overlap;
  for (const SnapshotRows& r : s) {
    step.push_back(r.step), frame.push_back(r.frame), time.push_back(r.time);
    eps.push_back(r.epsilon), sig.push_back(r.sigma);
    for (std::size_t k = 0; k < r.normal_force.size(); ++k) {
      pair.push_back(r.pair[k][0]), pair.push_back(r.pair[k][1]);
      fn.push_back(r.normal_force[k]), ft.push_back(r.tangential_force[k]);
      q.push_back(r.coulomb_ratio[k]);
      normal.insert(normal.end(), {0.0, 0.0, 1.0});
      overlap.push_back(1e-6);
    }
    offset.push_back(static_cast<long long>(fn.size()));
  }
  const auto ns = static_cast<hsize_t>(s.size()), m = static_cast<hsize_t>(fn.size());
  i64("step", step, {ns});
  f64("time", time, {ns});
  i64("frame", frame, {ns});
  f64("epsilon", eps, {ns});
  f64("sigma", sig, {ns});
  i64("offset", offset, {ns + 1});
  i64("pair", pair, {m, 2});
  f64("normal_force", fn, {m});
  f64("tangential_force", ft, {m});
  f64("coulomb_ratio", q, {m});
  f64("normal", normal, {m, 3});
  f64("overlap", overlap, {m});
}

inline void write_file(const fs::path& path, const Synthetic& s) {
  h5::Id fapl = h5::file_access_plist();
  h5::Id f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl));
  {
    h5::Id g = h5::create_group(f, "h5md");
    h5::Id c = h5::create_group(g, "creator");
    h5::write_string_attribute(c, "name", "granbeam");
  }
  {
    h5::Id p = h5::create_group(f, "parameters");
    h5::write_string_dataset(p, "config_effective", s.config_effective);
    h5::Id prov = h5::create_group(p, "provenance");
    h5::write_string_attribute(prov, "config_sha256", s.sha);
    h5::write_string_attribute(prov, "git_describe", "synthetic-1");
    for (const auto& [k, v] : s.provenance) h5::write_double_attribute(prov, k, v);
    if (!s.config_toml.empty()) h5::write_string_dataset(p, "config_toml", s.config_toml);
  }
  h5::Id obs = h5::create_group(f, "observables");
  if (!s.epsilon.empty()) {
    h5::TimeSeries e(obs, "epsilon", {}, "1"), g(obs, "sigma", {}, "Pa");
    for (std::size_t k = 0; k < s.epsilon.size(); ++k) {
      e.append(static_cast<long long>(k), s.observable_dt * k, &s.epsilon[k]);
      g.append(static_cast<long long>(k), s.observable_dt * k, &s.sigma[k]);
    }
  }
  for (const auto& [name, v] : s.observables) {
    h5::TimeSeries o(obs, name, {}, "1");
    for (std::size_t k = 0; k < v.size(); ++k)
      o.append(static_cast<long long>(k), s.observable_dt * k, &v[k]);
  }
  if (!s.frames.empty()) {
    h5::Id p = h5::create_group(f, "particles");
    h5::Id g = h5::create_group(p, "grains");
    const auto n = static_cast<hsize_t>(s.radius.size());
    h5::write_doubles(g, "radius", {n}, s.radius.data(), "m");
    h5::TimeSeries pos(g, "position", {n, 3}, "m");
    for (std::size_t k = 0; k < s.frames.size(); ++k)
      pos.append(static_cast<long long>(k), s.frame_dt * k, &s.frames[k][0].x);
    if (!s.membrane_frames.empty()) {
      h5::Id m = h5::create_group(p, "membrane");
      const auto nv = static_cast<hsize_t>(s.membrane_frames[0].size());
      h5::TimeSeries mpos(m, "position", {nv, 3}, "m");
      for (std::size_t k = 0; k < s.membrane_frames.size(); ++k)
        mpos.append(static_cast<long long>(k), s.frame_dt * k, &s.membrane_frames[k][0].x);
      h5::write_uint32s(m, "triangles", {static_cast<hsize_t>(s.triangles.size()), 3},
                        &s.triangles[0][0]);
    }
  }
}

struct Dat {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  double note(const std::string& key) const {
    for (const std::string& h : header)
      if (h.rfind("# " + key + " = ", 0) == 0) return std::stod(h.substr(key.size() + 5));
    ADD_FAILURE() << "no header line " << key;
    return NAN;
  }
  bool has(const std::string& text) const {
    for (const std::string& h : header)
      if (h.find(text) != std::string::npos) return true;
    return false;
  }
};

inline Dat read_dat(const fs::path& path) {
  std::ifstream in(path);
  Dat d;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      d.header.push_back(line);
      continue;
    }
    std::istringstream s(line);
    std::vector<double> row;
    std::string tok;
    while (s >> tok) row.push_back(tok == "NaN" ? NAN : std::stod(tok));
    d.rows.push_back(row);
  }
  return d;
}

// sigma = scale (E eps - B (tanh((eps - ec)/w) + tanh(ec/w))): inflection at ec = 0.03, sampled
// every 1e-4 to 0.08 like a bending run; sigma'' is negative below ec and positive above over
// more than the default Y_b filter's persistence (3 x 0.002) plus its edge.
inline Synthetic tanh_run(double scale) {
  Synthetic s;
  for (int k = 0; k <= 800; ++k) {
    const double e = 1e-4 * k;
    s.epsilon.push_back(e);
    s.sigma.push_back(scale * (5e6 * e - 2e4 * (std::tanh((e - 0.03) / 0.006) + std::tanh(5.0))));
  }
  return s;
}
inline const double kYUnit = 5e6 * 0.03 - 2e4 * std::tanh(5.0);  // Y_b of tanh_run(1)

inline std::vector<Vec3> cubic(int n, double a) {
  std::vector<Vec3> x;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) x.push_back({a * i, a * j, a * k});
  return x;
}

inline std::string cli(const std::string& args) {
  return exe("granbeam-analyze") + " " + args;
}

}  // namespace granbeam::test_support
