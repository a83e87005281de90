#include "sim/core/particles.hpp"

#include <numbers>

namespace granbeam {

void ParticleArrays::add(const Vec3& x, const Vec3& v, const Vec3& w, double r, double density,
                         int mat) {
  position.push_back(x);
  velocity.push_back(v);
  angular_velocity.push_back(w);
  force.push_back({});
  torque.push_back({});
  radius.push_back(0.0);
  mass.push_back(0.0);
  inv_mass.push_back(0.0);
  inv_inertia.push_back(0.0);
  id.push_back(static_cast<std::uint32_t>(id.size()));
  material.push_back(mat);
  set_radius(size() - 1, r, density);
}

void ParticleArrays::set_radius(std::size_t i, double r, double density) {
  radius[i] = r;
  mass[i] = density * (4.0 / 3.0) * std::numbers::pi * r * r * r;
  inv_mass[i] = 1.0 / mass[i];
  inv_inertia[i] = 1.0 / (0.4 * mass[i] * r * r);
}

}  // namespace granbeam
