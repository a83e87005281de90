// Coarse-grained displacement fields (analysis/coarse_grain.hpp).
#include <gtest/gtest.h>

#include "tests/unit/analysis_fixtures.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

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

TEST(AnalysisCoarseGrain, RigidTranslation_GivesZeroRelativeDisplacement) {
  // A beam-shaped lattice moved as a whole (as when it sinks on its supports): the beam's own
  // displacement at the fixed centre is the translation, and nothing is left relative to it.
  std::vector<Vec3> before;
  for (int i = 0; i <= 40; ++i)
    for (int j = -2; j <= 2; ++j)
      for (int k = -4; k <= 4; ++k) before.push_back({0.5 * i, 0.5 * j, 0.5 * k});
  const Vec3 shift{0.013, -0.004, -0.021};
  std::vector<Vec3> after;
  for (const Vec3& p : before) after.push_back(p + shift);
  const Vec3 centre{10.0, 0.0, 0.0};  // (L/2, 0, 0) of the undeformed beam, L = 20
  const Vec3 motion = beam_motion_at(before, after, centre, 0.5);
  EXPECT_NEAR(norm(motion - shift), 0.0, 1e-13);
  for (const Vec3& d : centre_relative_displacement(before, after, centre, motion))
    EXPECT_LT(norm(d), 1e-13);  // round-off of coordinates up to 20
  // The paper's formula without the centre's motion projects the translation instead.
  const auto raw = centre_relative_displacement(before, after, centre);
  EXPECT_NEAR(raw.front().x, shift.x * (0.0 - 10.0 + shift.x) / norm(after.front() - centre),
              1e-15);
}

TEST(AnalysisCoarseGrain, UniformCompressionAboutTheCentre_MovesEveryGrainTowardsIt) {
  // x -> c + 0.99 (x - c): every component of every grain's relative displacement is <= 0 and
  // equals -0.01 |x_k - c_k| (x_k - c_k) / |x - c| (the centre itself does not move).
  std::vector<Vec3> before, after;
  const Vec3 c{10.0, 0.0, 0.0};
  for (int i = 0; i <= 40; ++i)
    for (int k = -4; k <= 4; ++k) before.push_back({0.5 * i, 0.0, 0.5 * k});
  for (const Vec3& p : before) after.push_back(c + (p - c) * 0.99);
  const Vec3 motion = beam_motion_at(before, after, c, 0.5);
  EXPECT_LT(norm(motion), 1e-14);
  const auto d = centre_relative_displacement(before, after, c, motion);
  for (std::size_t i = 0; i < d.size(); ++i) {
    const Vec3 rel = after[i] - c;
    const double len = norm(rel);
    if (len == 0.0) continue;
    EXPECT_NEAR(d[i].x, -0.01 / 0.99 * rel.x * rel.x / len, 1e-12);
    EXPECT_NEAR(d[i].z, -0.01 / 0.99 * rel.z * rel.z / len, 1e-12);
  }
}

TEST(AnalysisCoarseGrain, NeutralPlane_IsWhereTheProfileChangesSign) {
  // v = -(xi - 0.3) at the bin centres of 10 bins: negative above 0.3, positive below; the
  // crossing lies between the bin centres 0.1 and 0.5, at 0.3 by linear interpolation.
  std::vector<double> xi, v;
  for (int b = 0; b < 10; ++b)
    for (int k = 0; k < 3; ++k) xi.push_back(-0.9 + 0.2 * b), v.push_back(-(xi.back() - 0.3));
  const NeutralPlane n = neutral_plane(xi, v, std::vector<std::uint8_t>(xi.size(), 1), 10);
  EXPECT_NEAR(n.xi, 0.3, 1e-12);
  EXPECT_EQ(n.crossings, 1);
  // Reversed sign (tension on top): no negative-above crossing.
  for (double& q : v) q = -q;
  const NeutralPlane r = neutral_plane(xi, v, std::vector<std::uint8_t>(xi.size(), 1), 10);
  EXPECT_TRUE(std::isnan(r.xi));
  EXPECT_EQ(r.crossings, 1);
}

TEST(AnalysisCoarseGrain, MidspanCentre_IsTheMidHeightOfTheGrainsAtHalfLength_WhereverTheBeamSank) {
  // A beam 20 long and 4 high that has sunk by 5, more than its half height: the midspan point is
  // (L/2, 0, -5), not the undeformed beam's (L/2, 0, 0), which lies outside it.
  std::vector<Vec3> x;
  for (int i = 0; i <= 40; ++i)
    for (int j = -2; j <= 2; ++j)
      for (int k = -4; k <= 4; ++k) x.push_back({0.5 * i, 0.5 * j, 0.5 * k - 5.0});
  const Vec3 c = beam_midspan_centre(x, 20.0, 0.5);
  EXPECT_EQ(c.x, 10.0);
  EXPECT_EQ(c.y, 0.0);
  EXPECT_NEAR(c.z, -5.0, 1e-15);
  EXPECT_THROW(beam_motion_at(x, x, {10.0, 0.0, 0.0}, 0.5), std::invalid_argument);
  EXPECT_THROW(beam_midspan_centre(x, 50.0, 0.5), std::invalid_argument);
}

TEST(AnalysisCoarseGrain, CompressionAboutAMovingCentre_IsMeasuredFromWhereTheCentreWent) {
  // x -> c + s + 0.99 (x - c) for a beam that has sunk below z = 0: the centre is found in the
  // reference frame, its motion is s, and every grain's relative displacement is
  // -0.01 (x - c)_k (x' - c - s)_k / |x' - c - s|, the compression seen from the moved centre.
  std::vector<Vec3> before, after;
  for (int i = 0; i <= 40; ++i)
    for (int j = -2; j <= 2; ++j)
      for (int k = -4; k <= 4; ++k) before.push_back({0.5 * i, 0.5 * j, 0.5 * k - 3.0});
  const Vec3 c = beam_midspan_centre(before, 20.0, 0.5), s{0.0, 0.0, -1.5};
  for (const Vec3& p : before) after.push_back(c + s + (p - c) * 0.99);
  const Vec3 motion = beam_motion_at(before, after, c, 0.5);
  EXPECT_NEAR(norm(motion - s), 0.0, 1e-13);
  const auto d = centre_relative_displacement(before, after, c, motion);
  for (std::size_t i = 0; i < d.size(); ++i) {
    const Vec3 rel = after[i] - c - s, u = (before[i] - c) * -0.01;
    const double len = norm(rel);
    if (len == 0.0) continue;
    EXPECT_NEAR(d[i].x, u.x * rel.x / len, 1e-12);
    EXPECT_NEAR(d[i].z, u.z * rel.z / len, 1e-12);
  }
}
