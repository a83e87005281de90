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

// The first half kick (h = dt/2) and the drift of particle i: the same operations as a half kick
// then a drift, so the same bits. With kKicks = 2 the previous step's second half kick comes
// first (the forces have not changed since): the same operations as half_kick, then this.
template <int kKicks = 1>
[[gnu::always_inline]] inline void kick_drift_one(ParticleArrays& p, long long i, double h,
                                                  double dt) {
  static_assert(kKicks == 1 || kKicks == 2);
  const Vec3 dv = p.force[i] * (h * p.inv_mass[i]);
  const Vec3 dw = p.torque[i] * (h * p.inv_inertia[i]);
  if constexpr (kKicks == 2) p.velocity[i] += dv, p.angular_velocity[i] += dw;
  p.velocity[i] += dv;
  p.angular_velocity[i] += dw;
  p.position[i] += p.velocity[i] * dt;
}

// The first half kick and the drift (x += v dt) in one pass: one sweep over the arrays instead
// of two; with kKicks = 2 also the previous step's second half kick.
template <int kKicks = 1>
inline void kick_drift(ParticleArrays& p, double dt) {
  const double h = 0.5 * dt;
  const long long n = static_cast<long long>(p.size());
#pragma omp parallel for schedule(static)
  for (long long i = 0; i < n; ++i) kick_drift_one<kKicks>(p, i, h, dt);
}

// What kick_drift_tracked measures and writes besides the kick and the drift.
struct DriftTracking {
  const std::vector<Vec3>* position_ref = nullptr;  // the neighbour list's references
  const std::vector<double>* radius_ref = nullptr;
  const std::vector<Vec3>* position_ref2 = nullptr;  // a second pair, or null
  const std::vector<double>* radius_ref2 = nullptr;
  double* rows = nullptr;               // rows [x y z R] to write, or null
  double motion = 0.0, motion2 = -1.0;  // out: max_motion_since each pair (-1: no second pair)
};

template <int kKicks, bool kRows, bool kSecond>
inline void kick_drift_tracked_impl(ParticleArrays& p, double dt, DriftTracking& t) {
  const double h = 0.5 * dt;
  const long long n = static_cast<long long>(p.size());
  const Vec3* xr = t.position_ref->data();
  const double* rr = t.radius_ref->data();
  [[maybe_unused]] const Vec3* xr2 = kSecond ? t.position_ref2->data() : nullptr;
  [[maybe_unused]] const double* rr2 = kSecond ? t.radius_ref2->data() : nullptr;
  double* rows = t.rows;
  double d2max = 0.0, grow_max = 0.0, d2max2 = 0.0, grow_max2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : d2max, grow_max, d2max2, grow_max2)
  for (long long i = 0; i < n; ++i) {
    kick_drift_one<kKicks>(p, i, h, dt);
    d2max = std::max(d2max, norm2(p.position[i] - xr[i]));
    grow_max = std::max(grow_max, p.radius[i] - rr[i]);
    if constexpr (kSecond) {
      d2max2 = std::max(d2max2, norm2(p.position[i] - xr2[i]));
      grow_max2 = std::max(grow_max2, p.radius[i] - rr2[i]);
    }
    if constexpr (kRows) write_position_row(p, static_cast<std::size_t>(i), rows + 4 * i);
  }
  t.motion = std::sqrt(d2max) + grow_max;
  t.motion2 = kSecond ? std::sqrt(d2max2) + grow_max2 : -1.0;
}

// kick_drift that also measures max_motion_since(p, position_ref, radius_ref) of the new
// positions (the same maximum, so the same value), the same for a second pair of references
// when given, and writes the rows [x y z R] of the new positions when asked: one pass over the
// particles instead of up to four. A reference of the wrong size gives an infinite motion.
template <int kKicks = 1>
inline void kick_drift_tracked(ParticleArrays& p, double dt, DriftTracking& t) {
  const std::size_t n = p.size();
  const bool first = t.position_ref->size() == n && t.radius_ref->size() == n;
  const bool second = t.position_ref2 && t.position_ref2->size() == n && t.radius_ref2 &&
                      t.radius_ref2->size() == n;
  if (!first) {
    // Only before the first build: no fusion needed.
    kick_drift<kKicks>(p, dt);
    for (std::size_t i = 0; t.rows && i < n; ++i) write_position_row(p, i, t.rows + 4 * i);
    t.motion = std::numeric_limits<double>::infinity();
    t.motion2 = t.position_ref2 ? std::numeric_limits<double>::infinity() : -1.0;
    return;
  }
  if (t.rows)
    second ? kick_drift_tracked_impl<kKicks, true, true>(p, dt, t)
           : kick_drift_tracked_impl<kKicks, true, false>(p, dt, t);
  else
    second ? kick_drift_tracked_impl<kKicks, false, true>(p, dt, t)
           : kick_drift_tracked_impl<kKicks, false, false>(p, dt, t);
  if (t.position_ref2 && !second) t.motion2 = std::numeric_limits<double>::infinity();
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
