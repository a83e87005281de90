#pragma once
// Velocity Verlet for translation and rotation of spheres (isotropic inertia).
//   v += (F/m) dt/2; x += v dt;  [forces at the new positions];  v += (F/m) dt/2
// Velocity-dependent forces (damping, friction) see the half-step velocity.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sim/core/particles.hpp"
#include "sim/core/simd.hpp"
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
// Returns the new position. Everything is read into locals first and written once (the arrays
// could alias for all the compiler knows, which would make it store and reload each update).
template <int kKicks = 1>
[[gnu::always_inline]] inline Vec3 kick_drift_one(ParticleArrays& p, long long i, double h,
                                                  double dt) {
  static_assert(kKicks == 1 || kKicks == 2);
  const Vec3 dv = p.force[i] * (h * p.inv_mass[i]);
  const Vec3 dw = p.torque[i] * (h * p.inv_inertia[i]);
  Vec3 v = p.velocity[i], w = p.angular_velocity[i];
  if constexpr (kKicks == 2) v += dv, w += dw;
  v += dv;
  w += dw;
  const Vec3 x = p.position[i] + v * dt;
  p.velocity[i] = v, p.angular_velocity[i] = w, p.position[i] = x;
  return x;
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
  bool scalar = false;                  // the reference loop only (the vector one: same bits)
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
  long long first = 0;  // the particles before it went through the vector loop
#if defined(GRANBEAM_SIMD_V8)
  if (!t.scalar) {
    // Eight particles at a time, their 3-vectors as three registers of 24 consecutive doubles:
    // the kick and the drift are the scalar loop's operations component by component, the
    // squared distances are summed per particle as norm2 does, and maxima do not depend on
    // the order they are taken in, so this gives the scalar loop's bits.
    using simd::V8;
    const long long chunks = n / 8;
    first = 8 * chunks;
#pragma omp parallel
    {
      V8 m1(0.0), g1(0.0), m2(0.0), g2(0.0);
#pragma omp for schedule(static) nowait
      for (long long c = 0; c < chunks; ++c) {
        const long long i = 8 * c;
        const double* pf = &p.force[i].x;
        const double* pt = &p.torque[i].x;
        double* pv = &p.velocity[i].x;
        double* pw = &p.angular_velocity[i].x;
        double* px = &p.position[i].x;
        V8 hm[3], hi[3];
        simd::spread3(V8(h) * V8::load(&p.inv_mass[i]), hm[0], hm[1], hm[2]);
        simd::spread3(V8(h) * V8::load(&p.inv_inertia[i]), hi[0], hi[1], hi[2]);
        V8 x[3];
        for (int k = 0; k < 3; ++k) {
          const V8 dv = V8::load(pf + 8 * k) * hm[k], dw = V8::load(pt + 8 * k) * hi[k];
          V8 v = V8::load(pv + 8 * k), w = V8::load(pw + 8 * k);
          if constexpr (kKicks == 2) v = v + dv, w = w + dw;
          v = v + dv, w = w + dw;
          x[k] = V8::load(px + 8 * k) + v * V8(dt);
          v.store(pv + 8 * k), w.store(pw + 8 * k), x[k].store(px + 8 * k);
        }
        const V8 r = V8::load(&p.radius[i]);
        auto dist2 = [&](const Vec3* ref) {
          V8 q[3];
          for (int k = 0; k < 3; ++k) {
            const V8 d = x[k] - V8::load(&ref[i].x + 8 * k);
            q[k] = d * d;
          }
          return (simd::column3(q[0], q[1], q[2], 0) + simd::column3(q[0], q[1], q[2], 1)) +
                 simd::column3(q[0], q[1], q[2], 2);
        };
        m1 = simd::max_keep(m1, dist2(xr));
        g1 = simd::max_keep(g1, r - V8::load(rr + i));
        if constexpr (kSecond) {
          m2 = simd::max_keep(m2, dist2(xr2));
          g2 = simd::max_keep(g2, r - V8::load(rr2 + i));
        }
        if constexpr (kRows) {
          __m512d row[4];
          simd::rows4(x[0], x[1], x[2], r, row);
          for (int k = 0; k < 4; ++k) _mm512_storeu_pd(rows + 4 * i + 8 * k, row[k]);
        }
      }
#pragma omp critical(granbeam_drift_max)
      {
        d2max = std::max(d2max, simd::max_lanes(m1)),
        grow_max = std::max(grow_max, simd::max_lanes(g1));
        d2max2 = std::max(d2max2, simd::max_lanes(m2)),
        grow_max2 = std::max(grow_max2, simd::max_lanes(g2));
      }
    }
  }
#endif
#pragma omp parallel for schedule(static) reduction(max : d2max, grow_max, d2max2, grow_max2)
  for (long long i = first; i < n; ++i) {
    const Vec3 x = kick_drift_one<kKicks>(p, i, h, dt);
    const double r = p.radius[i];
    d2max = std::max(d2max, norm2(x - xr[i]));
    grow_max = std::max(grow_max, r - rr[i]);
    if constexpr (kSecond) {
      d2max2 = std::max(d2max2, norm2(x - xr2[i]));
      grow_max2 = std::max(grow_max2, r - rr2[i]);
    }
    if constexpr (kRows) write_position_row(x, r, rows + 4 * i);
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
