#pragma once
// Contact time scales that bound the time step (docs/physics.md, "Time step").
#include <cmath>
#include <numbers>

#include "sim/contact/materials.hpp"

namespace granbeam {

// Rayleigh time T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), G = E/(2(1+nu)).
inline double rayleigh_time(double radius, const Material& m) {
  const double g = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
  return std::numbers::pi * radius * std::sqrt(m.density / g) / (0.1631 * m.poisson_ratio + 0.8766);
}

// Elastic Hertz contact duration t_c = 2.868 (m_eff^2 / (R_eff E*^2 v))^{1/5}.
inline double hertz_contact_time(double m_eff, double r_eff, double e_star, double speed) {
  return 2.868 * std::pow(m_eff * m_eff / (r_eff * e_star * e_star * speed), 0.2);
}

}  // namespace granbeam
