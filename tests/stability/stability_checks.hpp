#pragma once
// Checks shared by the stability suite: what every hard case must satisfy, measured on a live
// State or on the frames of an output file (read with the sim/io readers).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "sim/core/watchdog.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/hdf5_util.hpp"
#include "sim/membrane/membrane_geometry.hpp"
#include "sim/scene/scene.hpp"

namespace granbeam::test_support {

inline constexpr double kNuGrain = 0.245;

// Hertz overlap under a normal force f: f = (4/3) E* sqrt(R_eff) xi^{3/2}.
inline double hertz_overlap(double f, double e_star, double r_eff) {
  return std::pow(f / (4.0 / 3.0 * e_star * std::sqrt(r_eff)), 2.0 / 3.0);
}

// Mean-field overlap of two equal grains of radius r (modulus e, Poisson ratio nu) under a
// confining pressure p, relative to r: a contact carries about p (2r)^2 (one contact per grain
// cross-section), E* = e / (2 (1 - nu^2)), R_eff = r/2.
inline double hertz_pressure_overlap(double p, double r, double e, double nu = kNuGrain) {
  return hertz_overlap(p * 4.0 * r * r, e / (2.0 * (1.0 - nu * nu)), 0.5 * r) / r;
}

// The same for a grain pressed on the membrane by its patch p (2r)^2 of the pressure:
// 1/E* = (1 - nu^2)/e + (1 - nu_m^2)/e_m, R_eff = r.
inline double hertz_membrane_overlap(double p, double r, double e, double e_m, double nu_m,
                                     double nu = kNuGrain) {
  const double e_star = 1.0 / ((1.0 - nu * nu) / e + (1.0 - nu_m * nu_m) / e_m);
  return hertz_overlap(p * 4.0 * r * r, e_star, r) / r;
}

// Largest grain-grain overlap xi / min(R_i, R_j).
inline double max_grain_overlap(const std::vector<Vec3>& x, const std::vector<double>& r) {
  double m = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const double xi = r[i] + r[j] - norm(x[i] - x[j]);
      if (xi > 0.0) m = std::max(m, xi / std::min(r[i], r[j]));
    }
  return m;
}

// Largest grain-membrane overlap (R - distance to the closest triangle) / R.
inline double max_membrane_overlap(const std::vector<Vec3>& x, const std::vector<double>& r,
                                   const std::vector<Vec3>& v,
                                   const std::vector<std::uint32_t>& tri) {
  double m = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t t = 0; t + 2 < tri.size(); t += 3) {
      const TrianglePoint c =
          closest_point_on_triangle(x[i], v[tri[t]], v[tri[t + 1]], v[tri[t + 2]]);
      m = std::max(m, (r[i] - norm(x[i] - c.point)) / r[i]);
    }
  return m;
}

// Smallest winding number of the grain centres about the membrane: 1 inside, 0 outside, so
// anything below 1/2 is a grain that left.
inline double min_winding(const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                          const std::vector<std::uint32_t>& tri) {
  double m = std::numeric_limits<double>::infinity();
  for (const Vec3& p : x) m = std::min(m, winding_number(v, tri, p));
  return m;
}

inline bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double a) { return std::isfinite(a); });
}

inline std::vector<Vec3> as_vec3(const double* d, std::size_t n) {
  std::vector<Vec3> out(n);
  for (std::size_t k = 0; k < n; ++k) out[k] = {d[3 * k], d[3 * k + 1], d[3 * k + 2]};
  return out;
}

// The frames of one output file.
struct Frames {
  std::size_t count = 0, grains = 0, vertices = 0;
  std::vector<double> time;
  std::vector<double> position, velocity, angular_velocity;  // [frames][N][3]
  std::vector<double> radius;                                // [frames][N] (repeated if fixed)
  std::vector<double> membrane_position, membrane_velocity;  // [frames][V][3]
  std::vector<std::uint32_t> triangles;
  std::vector<double> grain_ke, membrane_ke;  // J, [frames]

  std::vector<Vec3> grains_at(std::size_t f) const {
    return as_vec3(position.data() + 3 * grains * f, grains);
  }
  std::vector<double> radii_at(std::size_t f) const {
    return {radius.begin() + static_cast<long>(grains * f),
            radius.begin() + static_cast<long>(grains * (f + 1))};
  }
  std::vector<Vec3> membrane_at(std::size_t f) const {
    return as_vec3(membrane_position.data() + 3 * vertices * f, vertices);
  }
};

inline std::vector<double> observable(const std::string& file, const std::string& name) {
  h5::Id f(open_granbeam_file(file));
  const std::string path = "/observables/" + name + "/value";
  return h5::read_doubles(f, path, h5::dataset_shape(f, path));
}

inline Frames read_frames(const std::string& file) {
  h5::Id f(open_granbeam_file(file));
  auto all = [&](const std::string& p) { return h5::read_doubles(f, p, h5::dataset_shape(f, p)); };
  Frames fr;
  const auto shape = h5::dataset_shape(f, "/particles/grains/position/value");
  fr.count = shape.at(0);
  fr.grains = shape.at(1);
  fr.time = all("/particles/grains/position/time");
  fr.position = all("/particles/grains/position/value");
  fr.velocity = all("/particles/grains/velocity/value");
  fr.angular_velocity = all("/particles/grains/angular_velocity/value");
  if (h5::exists(f, "/particles/grains/radius/value")) {
    fr.radius = all("/particles/grains/radius/value");
  } else {
    const std::vector<double> r = all("/particles/grains/radius");
    for (std::size_t k = 0; k < fr.count; ++k)
      fr.radius.insert(fr.radius.end(), r.begin(), r.end());
  }
  fr.grain_ke = all("/observables/kinetic_energy/value");
  if (h5::exists(f, "/particles/membrane")) {
    fr.membrane_position = all("/particles/membrane/position/value");
    fr.membrane_velocity = all("/particles/membrane/velocity/value");
    fr.vertices = h5::dataset_shape(f, "/particles/membrane/position/value").at(1);
    fr.triangles = h5::read_u32s(f, "/particles/membrane/triangles", {0, 3});
    fr.membrane_ke = all("/observables/membrane/kinetic_energy/value");
  }
  return fr;
}

// The scene stored in an output file, rebuilt on its final state (as --resume does).
inline Scene stored_scene(const LoadedCheckpoint& cp) {
  const std::string base = std::filesystem::path(cp.config_source).parent_path().string();
  Scene s =
      load_scene_text(cp.config_toml, cp.config_source, {}, base.empty() ? "." : base, &cp.state);
  s.simulation->initialize_from_checkpoint(cp.state.dt);
  return s;
}

// dt is the automatic choice (the smallest dt_auto) and at or below every hard limit.
inline void expect_dt_within_limits(const State& s, const std::vector<StabilityLimit>& limits) {
  ASSERT_FALSE(limits.empty());
  double auto_dt = std::numeric_limits<double>::infinity();
  for (const auto& l : limits) {
    EXPECT_LE(s.dt, l.dt_max) << l.effect << ": " << l.reason;
    auto_dt = std::min(auto_dt, l.dt_auto);
  }
  // The selector ran on the stage's initial radii; radii are fixed from jam on, so the final
  // state gives the same limits to round-off of the mass recomputation.
  EXPECT_NEAR(s.dt, auto_dt, 1e-9 * auto_dt);
}

}  // namespace granbeam::test_support
