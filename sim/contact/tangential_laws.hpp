#pragma once
// Tangential laws. Each declares through kHasHistory whether it keeps a spring per contact;
// the pair loops are templates over the law, so a frictionless scene never touches history.
#include <cmath>

#include "sim/contact/materials.hpp"
#include "sim/core/vec3.hpp"

namespace granbeam {

// Frictionless: no tangential force, no history, no work.
struct NoTangential {
  static constexpr const char* kName = "none";
  static constexpr bool kHasHistory = false;
};

// Kruggel-Emden spring with Coulomb cap (physics.md, "Tangential force"):
//   k_t = f_t sqrt(R_eff xi); F_t = -(2/3) k_t xi_t - gamma sqrt(m_eff k_t) v_t;
//   |F_t| <= mu F_n, and on slip the spring is reset to the capped elastic force.
struct KruggelEmdenTangential {
  static constexpr const char* kName = "kruggel_emden";
  static constexpr bool kHasHistory = true;

  // spring: the contact's tangential displacement, updated in place. n: unit normal (j -> i).
  // v_t: tangential relative velocity of i's contact point. Returns the force on i.
  static Vec3 force(const ContactParameters& p, double sqrt_reff, double sqrt_xi, double m_eff,
                    double f_n, const Vec3& n, const Vec3& v_t, double dt, Vec3& spring) {
    // Rotate the spring back into the current tangent plane, keeping its length.
    const double s2 = norm2(spring);
    if (s2 > 0.0) {
      const Vec3 projected = spring - n * dot(n, spring);
      const double p2 = norm2(projected);
      spring = p2 > 0.0 ? projected * std::sqrt(s2 / p2) : Vec3{};
    }
    spring += v_t * dt;
    const double k_t = p.tangential_factor * sqrt_reff * sqrt_xi;
    Vec3 f_t = spring * (-2.0 / 3.0 * k_t) - v_t * (p.tangential_damping * std::sqrt(m_eff * k_t));
    const double f2 = norm2(f_t);
    const double cap = p.friction * f_n;
    if (f2 > cap * cap) {
      // Slip: cap the force along the trial direction, reset the spring to its elastic part.
      f_t *= cap / std::sqrt(f2);
      spring = f_t * (-1.5 / k_t);
    }
    return f_t;
  }
};

}  // namespace granbeam
