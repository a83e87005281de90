#pragma once
// Velocity Verlet for translation and rotation of spheres (isotropic inertia).
//   v += (F/m) dt/2; x += v dt;  [forces at the new positions];  v += (F/m) dt/2
// Velocity-dependent forces (damping, friction) see the half-step velocity.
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
