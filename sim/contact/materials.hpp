#pragma once
// Materials and the per-pair contact parameters derived from them (docs/physics.md, "Normal force"
// and "Tangential force"). Unlike materials mix by effective moduli; see docs/scene-format.md.
#include <string>
#include <vector>

namespace granbeam {

struct Material {
  std::string name;
  double density = 2000.0;          // kg/m^3
  double youngs_modulus = 1.0e8;    // Pa
  double poisson_ratio = 0.245;     // -
  double dissipation_A = 7.0e-6;    // s (Brilliantov); 0 = elastic
  double friction = 0.3;            // Coulomb mu
  double tangential_damping = 0.3;  // gamma
};

// Everything the contact laws need for one pair of materials, precomputed once.
struct ContactParameters {
  double effective_modulus = 0.0;   // E*, 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2
  double hertz_factor = 0.0;        // (4/3) E*, so rho_H = hertz_factor sqrt(R_eff)
  double dissipation_A = 0.0;       // s
  double tangential_factor = 0.0;   // k_t = tangential_factor sqrt(R_eff xi)
  double friction = 0.0;            // mu
  double tangential_damping = 0.0;  // gamma
};

// Optional explicit values for one pair of materials (scene key [[interactions]]).
struct InteractionOverride {
  int a = -1, b = -1;
  double friction = -1.0, dissipation_A = -1.0, tangential_damping = -1.0;  // < 0: mixed default
};

class MaterialTable {
 public:
  MaterialTable() = default;
  // tangential_prefactor multiplies Mindlin's 8 G*; the paper's k_t is prefactor 2
  // (docs/physics.md).
  MaterialTable(std::vector<Material> materials, double tangential_prefactor,
                const std::vector<InteractionOverride>& overrides = {});

  int size() const { return static_cast<int>(materials_.size()); }
  const Material& material(int i) const { return materials_[i]; }
  const std::vector<Material>& materials() const { return materials_; }
  int index_of(const std::string& name) const;  // -1 when absent
  const ContactParameters& pair(int a, int b) const { return pairs_[a * size() + b]; }
  double tangential_prefactor() const { return tangential_prefactor_; }

 private:
  std::vector<Material> materials_;
  std::vector<ContactParameters> pairs_;
  double tangential_prefactor_ = 2.0;
};

}  // namespace granbeam
