#pragma once
// Velocity Verlet for translation and rotation of spheres (isotropic inertia).
//   v += (F/m) dt/2; x += v dt;  [forces at the new positions];  v += (F/m) dt/2
// Velocity-dependent forces (damping, friction) see the half-step velocity.
#include "sim/core/particles.hpp"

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

inline void drift(ParticleArrays& p, double dt) {
  const long long n = static_cast<long long>(p.size());
#pragma omp parallel for schedule(static)
  for (long long i = 0; i < n; ++i) p.position[i] += p.velocity[i] * dt;
}

}  // namespace granbeam
