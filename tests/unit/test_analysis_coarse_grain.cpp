// Coarse-grained displacement fields (analysis/coarse_grain.hpp).
#include <gtest/gtest.h>

#include "tests/unit/analysis_fixtures.hpp"

#include <cmath>
#include <random>

#include "analysis/coarse_grain.hpp"

using namespace granbeam;
using namespace granbeam::analysis;

using granbeam::test_support::cubic_lattice;

TEST(AnalysisCoarseGrain, UniformDisplacement_IsReturnedEverywhere) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::vector<Vec3> x(2000), q(300);
  for (Vec3& p : x) p = {u(rng), u(rng), u(rng)};
  for (Vec3& p : q) p = {u(rng), u(rng), u(rng)};
  const Vec3 d{1e-4, -2e-4, 3e-5};
  std::vector<double> mass(x.size());
  for (double& m : mass) m = 1.0 + u(rng);
  for (const auto& w : {std::vector<double>{}, mass}) {
    const CoarseField f = coarse_grain(x, std::vector<Vec3>(x.size(), d), w, q, 1.0);
    for (std::size_t k = 0; k < q.size(); ++k) {
      ASSERT_GT(f.density[k], 0.0);
      EXPECT_NEAR(f.value[k].x, d.x, 1e-18);
      EXPECT_NEAR(f.value[k].y, d.y, 1e-18);
      EXPECT_NEAR(f.value[k].z, d.z, 1e-18);
    }
  }
}

TEST(AnalysisCoarseGrain, LinearField_AtInteriorLatticeSite_IsExact) {
  // Kernel weights are symmetric about a lattice site, so a linear field averages to its value.
  const auto x = cubic_lattice(11, 1.0);
  std::vector<Vec3> u;
  for (const Vec3& p : x) u.push_back({0.01 * p.x + 0.002 * p.z, -0.003 * p.y, 0.004 * p.x});
  const Vec3 site{5, 5, 5};
  const CoarseField f = coarse_grain(x, u, {}, {site}, 1.0);
  EXPECT_NEAR(f.value[0].x, 0.01 * 5 + 0.002 * 5, 1e-15);
  EXPECT_NEAR(f.value[0].y, -0.003 * 5, 1e-15);
  EXPECT_NEAR(f.value[0].z, 0.004 * 5, 1e-15);
  // The density of a unit lattice is 1 per unit volume up to the lattice sampling of the
  // kernel's cut at 3w: the 30 sites at exactly |r| = 3w (excluded, 7.3e-4 each) bound it by 2.2%.
  EXPECT_NEAR(f.density[0], 1.0, 0.022);
}

TEST(AnalysisCoarseGrain, CentreRelativeDisplacement_ProjectsComponentwise) {
  const auto d = centre_relative_displacement({{3, 0, 4}}, {{3.3, 0.1, 4}}, {0, 0, 0});
  // after - centre = (3.3, 0.1, 4) / |.|; displacement (0.3, 0.1, 0).
  const double len = std::sqrt(3.3 * 3.3 + 0.01 + 16);
  EXPECT_NEAR(d[0].x, 0.3 * 3.3 / len, 1e-15);
  EXPECT_NEAR(d[0].y, 0.1 * 0.1 / len, 1e-15);
  EXPECT_EQ(d[0].z, 0.0);
}
