#pragma once
// Normal law: Hertz with Brilliantov / Kuwabara-Kono damping (docs/physics.md, "Normal force").
//   F_n = max(0, rho_H (xi^{3/2} + (3/2) A xi^{1/2} xi_dot)),  rho_H = (4/3) E* sqrt(R_eff)
// xi_dot > 0 while approaching, so damping opposes approach (the paper's minus sign is a slip).
#include <cmath>

#include "sim/contact/materials.hpp"
#include "sim/contact/time_scales.hpp"
#include "sim/core/simd.hpp"

namespace granbeam {

struct HertzBrilliantovNormal {
  static constexpr const char* kName = "hertz_brilliantov";

  static double force(const ContactParameters& p, double sqrt_reff, double xi, double sqrt_xi,
                      double xi_dot) {
    // xi + (3/2) A xi_dot with one rounding (std::fma), as the vector kernels do.
    const double f =
        p.hertz_factor * sqrt_reff * sqrt_xi * std::fma(1.5 * p.dissipation_A, xi_dot, xi);
    return f > 0.0 ? f : 0.0;
  }
  // force() for V::kWidth contacts at once (the particle and wall vector kernels): the same IEEE
  // operations lane by lane, so every lane has the scalar bits. A lane out of contact passes
  // xi = 0 and gets an exact zero.
  template <class V>
  [[gnu::always_inline]] static inline V force_lanes(const ContactParameters& p, V sqrt_reff, V xi,
                                                     V sqrt_xi, V xi_dot) {
    const V f = V(p.hertz_factor) * sqrt_reff * sqrt_xi *
                simd::mul_add(V(1.5 * p.dissipation_A), xi_dot, xi);
    const V zero(0.0);
    return simd::select(f > zero, f, zero);
  }
  // The duration of an elastic contact at impact speed `speed` (the time scale the automatic
  // step resolves, docs/physics.md "Time step"), and its name in the step's reason.
  static constexpr const char* kContactTimeName = "Hertz contact time";
  static double contact_time(double m_eff, double r_eff, double e_star, double speed) {
    return hertz_contact_time(m_eff, r_eff, e_star, speed);
  }
  // Elastic potential of the Hertz spring, (2/5) rho_H xi^{5/2}.
  static double elastic_energy(const ContactParameters& p, double sqrt_reff, double xi) {
    return 0.4 * p.hertz_factor * sqrt_reff * xi * xi * std::sqrt(xi);
  }
};

}  // namespace granbeam
