#include <gtest/gtest.h>

#include <cmath>

#include "sim/contact/materials.hpp"
#include "tests/unit/material_fixtures.hpp"

using namespace granbeam;
using granbeam::test_support::grain;

TEST(Materials, EqualMaterials_ReduceToThePapersHertzAndTangentialStiffness) {
  const MaterialTable t({grain()}, 2.0);
  const ContactParameters& p = t.pair(0, 0);
  const double E = 1e8, nu = 0.245, R = 1.25e-3, xi = 1e-5;
  // rho_H = 2 E sqrt(R_eff) / (3 (1 - nu^2)) for equal materials (docs/physics.md).
  EXPECT_NEAR(p.hertz_factor * std::sqrt(R), 2 * E * std::sqrt(R) / (3 * (1 - nu * nu)), 1e-6);
  // k_t = 8 E / (2 (1+nu)(2-nu)) sqrt(R_eff xi), the paper's value.
  EXPECT_NEAR(p.tangential_factor * std::sqrt(R * xi),
              8 * E / (2 * (1 + nu) * (2 - nu)) * std::sqrt(R * xi), 1e-9);
}

TEST(Materials, UnlikeMaterials_MixEffectiveModulusAndOverridesApply) {
  Material steel = grain();
  steel.name = "steel";
  steel.youngs_modulus = 2e11;
  steel.poisson_ratio = 0.3;
  steel.friction = 0.5;
  InteractionOverride o;
  o.a = 0, o.b = 1, o.friction = 1.2;
  const MaterialTable t({grain(), steel}, 2.0, {o});
  const double e_star = 1.0 / ((1 - 0.245 * 0.245) / 1e8 + (1 - 0.09) / 2e11);
  EXPECT_NEAR(t.pair(0, 1).effective_modulus, e_star, 1e-6 * e_star);
  EXPECT_DOUBLE_EQ(t.pair(0, 1).hertz_factor, t.pair(1, 0).hertz_factor);
  EXPECT_DOUBLE_EQ(t.pair(0, 1).friction, 1.2);
  EXPECT_DOUBLE_EQ(t.pair(1, 0).friction, 1.2);
  EXPECT_DOUBLE_EQ(t.pair(1, 1).friction, 0.5);
}
