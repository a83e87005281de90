#pragma once
// Shared set-ups for the membrane tests: a flat patch or cuboid membrane with grains, driven
// through the Effect interface directly.
#include <cmath>
#include <memory>
#include <numbers>

#include "sim/contact/hertz_brilliantov_normal.hpp"
#include "sim/contact/materials.hpp"
#include "sim/contact/no_tangential.hpp"
#include "sim/contact/tangential_laws.hpp"
#include "sim/membrane/membrane_contacts.hpp"
#include "sim/membrane/membrane_edge_springs.hpp"
#include "sim/membrane/membrane_mesh.hpp"
#include "sim/membrane/membrane_pressure.hpp"

namespace granbeam::membrane_test {

constexpr double kEm = 1.0e7, kThickness = 3.0e-4, kRhoM = 2000.0;

// Materials: 0 = grain (E_p = 100 MPa), 1 = membrane (E_m = 10 MPa); grain-membrane mu = mu.
inline MaterialTable materials(double mu, double tangential_damping = 0.3,
                               double dissipation = 0.0) {
  Material g;
  g.name = "grain";
  g.dissipation_A = dissipation;
  g.friction = mu;
  g.tangential_damping = tangential_damping;
  Material m = g;
  m.name = "membrane";
  m.youngs_modulus = kEm;
  m.poisson_ratio = 0.49;
  return MaterialTable({g, m}, 2.0);
}

inline std::size_t count_nonzero(const std::vector<Vec3>& f) {
  std::size_t n = 0;
  for (const Vec3& v : f) n += v != Vec3{};
  return n;
}

}  // namespace granbeam::membrane_test
