#pragma once
// Velocity Verlet for translation and rotation of spheres (isotropic inertia).
//   v += (F/m) dt/2; x += v dt;  [forces at the new positions];  v += (F/m) dt/2
// Velocity-dependent forces (damping, friction) see the half-step velocity.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sim/core/particles.hpp"
#include "sim/core/state.hpp"

namespace granbeam {

inline void half_kick(ParticleArrays& p, double dt) {
  const double h = 0.5 * dt;
  const long long n = static_cast<long long>(p.size());
#pragma omp parallel for schedule(static)
  for (long long i = 0; i < n; ++i) {
    p.velocity[i] += p.force[i] * (h * p.inv_mass[i]);
    p.angular_velocity[i] += p.torque[i] * (h * p.inv_inertia[i]);
  }
}

// The first half kick and the drift (x += v dt) in one pass: the same operations per particle as
// a half kick then a drift, so the same bits, with one sweep over the arrays instead of two.
inline void kick_drift(ParticleArrays& p, double dt) {
  const double h = 0.5 * dt;
  const long long n = static_cast<long long>(p.size());
#pragma omp parallel for schedule(static)
  for (long long i = 0; i < n; ++i) {
    p.velocity[i] += p.force[i] * (h * p.inv_mass[i]);
    p.angular_velocity[i] += p.torque[i] * (h * p.inv_inertia[i]);
    p.position[i] += p.velocity[i] * dt;
  }
}

// kick_drift that also returns max_motion_since(p, position_ref, radius_ref) of the new
// positions (the same maximum, so the same value) and, when rows is not null, writes the rows
// [x y z R] of the new positions: one pass over the particles instead of three.
template <bool kRows>
inline double kick_drift_tracked_impl(ParticleArrays& p, double dt,
                                      const std::vector<Vec3>& position_ref,
                                      const std::vector<double>& radius_ref, double* rows) {
  const double h = 0.5 * dt;
  const long long n = static_cast<long long>(p.size());
  double d2max = 0.0, grow_max = 0.0;
#pragma omp parallel for schedule(static) reduction(max : d2max, grow_max)
  for (long long i = 0; i < n; ++i) {
    p.velocity[i] += p.force[i] * (h * p.inv_mass[i]);
    p.angular_velocity[i] += p.torque[i] * (h * p.inv_inertia[i]);
    p.position[i] += p.velocity[i] * dt;
    d2max = std::max(d2max, norm2(p.position[i] - position_ref[i]));
    grow_max = std::max(grow_max, p.radius[i] - radius_ref[i]);
    if constexpr (kRows) {
      double* x = rows + 4 * i;
      x[0] = p.position[i].x, x[1] = p.position[i].y, x[2] = p.position[i].z, x[3] = p.radius[i];
    }
  }
  return std::sqrt(d2max) + grow_max;
}

inline double kick_drift_tracked(ParticleArrays& p, double dt,
                                 const std::vector<Vec3>& position_ref,
                                 const std::vector<double>& radius_ref, double* rows) {
  if (position_ref.size() != p.size() || radius_ref.size() != p.size()) {
    kick_drift(p, dt);
    for (std::size_t i = 0; rows && i < p.size(); ++i) {
      double* x = rows + 4 * i;
      x[0] = p.position[i].x, x[1] = p.position[i].y, x[2] = p.position[i].z, x[3] = p.radius[i];
    }
    return std::numeric_limits<double>::infinity();
  }
  return rows ? kick_drift_tracked_impl<true>(p, dt, position_ref, radius_ref, rows)
              : kick_drift_tracked_impl<false>(p, dt, position_ref, radius_ref, nullptr);
}

// Membrane vertices: translation only; a fixed vertex has inv_mass = 0 and zero velocity, so the
// same loops leave it in place (no branch), and loops over zero vertices cost nothing.
inline void half_kick(MembraneState& m, double dt) {
  const double h = 0.5 * dt;
  for (std::size_t i = 0; i < m.size(); ++i) m.velocity[i] += m.force[i] * (h * m.inv_mass[i]);
}

inline void kick_drift(MembraneState& m, double dt) {
  const double h = 0.5 * dt;
  for (std::size_t i = 0; i < m.size(); ++i) {
    m.velocity[i] += m.force[i] * (h * m.inv_mass[i]);
    m.position[i] += m.velocity[i] * dt;
  }
}

}  // namespace granbeam
