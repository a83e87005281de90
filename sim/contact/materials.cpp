#include "sim/contact/materials.hpp"

namespace granbeam {

MaterialTable::MaterialTable(std::vector<Material> materials, double tangential_prefactor,
                             const std::vector<InteractionOverride>& overrides)
    : materials_(std::move(materials)), tangential_prefactor_(tangential_prefactor) {
  const int n = size();
  pairs_.resize(static_cast<std::size_t>(n * n));
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const Material& m1 = materials_[a];
      const Material& m2 = materials_[b];
      ContactParameters p;
      // docs/physics.md: 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2; rho_H = (4/3) E* sqrt(R_eff).
      p.effective_modulus = 1.0 / ((1.0 - m1.poisson_ratio * m1.poisson_ratio) / m1.youngs_modulus +
                                   (1.0 - m2.poisson_ratio * m2.poisson_ratio) / m2.youngs_modulus);
      p.hertz_factor = 4.0 / 3.0 * p.effective_modulus;
      // Mindlin: 1/G* = (2-nu1)/G1 + (2-nu2)/G2, G = E/(2(1+nu)); k_t = prefactor * 8 G* sqrt(R
      // xi). For equal materials, prefactor 2 gives the paper's 8E/(2(1+nu)(2-nu)) sqrt(R xi).
      const double g1 = m1.youngs_modulus / (2.0 * (1.0 + m1.poisson_ratio));
      const double g2 = m2.youngs_modulus / (2.0 * (1.0 + m2.poisson_ratio));
      const double g_star = 1.0 / ((2.0 - m1.poisson_ratio) / g1 + (2.0 - m2.poisson_ratio) / g2);
      p.tangential_factor = tangential_prefactor_ * 8.0 * g_star;
      // Unlike materials: arithmetic means of the dissipative and frictional constants.
      p.dissipation_A = 0.5 * (m1.dissipation_A + m2.dissipation_A);
      p.friction = 0.5 * (m1.friction + m2.friction);
      p.tangential_damping = 0.5 * (m1.tangential_damping + m2.tangential_damping);
      pairs_[a * n + b] = p;
    }
  }
  for (const InteractionOverride& o : overrides) {
    for (auto [a, b] : {std::pair{o.a, o.b}, std::pair{o.b, o.a}}) {
      ContactParameters& p = pairs_[a * n + b];
      if (o.friction >= 0.0) p.friction = o.friction;
      if (o.dissipation_A >= 0.0) p.dissipation_A = o.dissipation_A;
      if (o.tangential_damping >= 0.0) p.tangential_damping = o.tangential_damping;
    }
  }
}

int MaterialTable::index_of(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (materials_[i].name == name) return i;
  return -1;
}

}  // namespace granbeam
