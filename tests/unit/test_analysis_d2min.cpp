// D2min: zero for affine motion, the analytic value for a displaced particle; its spatial
// autocorrelation (analysis/d2min.hpp).
#include <gtest/gtest.h>

#include "tests/unit/analysis_fixtures.hpp"

#include <cmath>
#include <random>

#include "analysis/d2min.hpp"

using namespace granbeam;
using namespace granbeam::analysis;

using granbeam::test_support::cubic_lattice;

TEST(AnalysisD2min, AffineDeformation_GivesZeroAndRecoversTheMap) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  auto ref = cubic_lattice(6, 1.0);
  for (Vec3& p : ref) p += Vec3{jitter(rng), jitter(rng), jitter(rng)};
  const double F[3][3] = {{1.01, 0.003, -0.002}, {0.004, 0.995, 0.001}, {-0.001, 0.002, 1.007}};
  std::vector<Vec3> cur;
  for (const Vec3& p : ref)
    cur.push_back(Vec3{F[0][0] * p.x + F[0][1] * p.y + F[0][2] * p.z,
                       F[1][0] * p.x + F[1][1] * p.y + F[1][2] * p.z,
                       F[2][0] * p.x + F[2][1] * p.y + F[2][2] * p.z} +
                  Vec3{0.3, -0.2, 0.1});
  const D2minResult r = d2min(ref, cur, 1.5, {});
  std::size_t ok = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (r.status[i] != D2minStatus::ok) continue;
    ++ok;
    EXPECT_LT(r.d2min[i], 1e-26) << i;  // round-off of O(1) coordinates: (1e-13)^2
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) EXPECT_NEAR(r.deformation[i][3 * a + b], F[a][b], 1e-12);
  }
  EXPECT_GT(ok, ref.size() * 9 / 10);
}

TEST(AnalysisD2min, DisplacedParticle_WithCentrosymmetricNeighbours_GivesItsDisplacementSquared) {
  // Simple cubic, cutoff 1.5 a: 6 + 12 neighbours, sum d_j = 0, so moving particle i by delta
  // gives X = Y, J = 1 and D2min(i) = |delta|^2 exactly.
  const auto ref = cubic_lattice(5, 1.0);
  auto cur = ref;
  const std::size_t centre = 2 * 25 + 2 * 5 + 2;
  const Vec3 delta{0.03, -0.02, 0.01};
  cur[centre] += delta;
  const D2minResult r = d2min(ref, cur, 1.5, {});
  EXPECT_EQ(r.neighbours[centre], 18);
  EXPECT_NEAR(r.d2min[centre], norm2(delta), 1e-12 * norm2(delta));
  // A particle with no moving neighbour keeps D2min = 0.
  EXPECT_LT(r.d2min[0], 1e-28);
}

TEST(AnalysisD2min, Exclusions_AreCounted) {
  auto ref = cubic_lattice(3, 1.0);
  ref.push_back({10, 10, 10});  // isolated: no neighbours, Y singular
  std::vector<int> contacts(ref.size(), 6);
  contacts[0] = 2;  // fewer than 3 contacts
  const D2minResult r = d2min(ref, ref, 1.5, contacts);
  EXPECT_EQ(r.status[0], D2minStatus::few_contacts);
  EXPECT_EQ(r.status.back(), D2minStatus::singular);
  EXPECT_EQ(r.excluded_few_contacts, 1u);
  EXPECT_EQ(r.excluded_singular, 1u);
}

TEST(AnalysisD2min, Autocorrelation_OfConstantField_IsOne) {
  const auto x = cubic_lattice(6, 1.0);
  const std::vector<double> v(x.size(), 0.7);
  const std::vector<std::uint8_t> valid(x.size(), 1);
  const Autocorrelation c = autocorrelation(x, v, valid, 3.0, 6);
  for (std::size_t b = 0; b < c.c.size(); ++b)
    if (c.particles[b] > 0) {
      EXPECT_NEAR(c.c[b], 1.0, 1e-14) << b;
    }
  EXPECT_NEAR(c.c0, 0.49, 1e-14);  // mean of 216 equal squares
}

TEST(AnalysisD2min, Autocorrelation_OfUncorrelatedUniformValues_IsMeanSquaredOverMeanSquare) {
  // D ~ U(0, 1) independent: C(r > 0) = E[D]^2 = 1/4, C(0) = E[D^2] = 1/3, ratio 3/4.
  const auto x = cubic_lattice(14, 1.0);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> v(x.size());
  for (double& d : v) d = u(rng);
  const Autocorrelation c = autocorrelation(x, v, std::vector<std::uint8_t>(x.size(), 1), 3.0, 3);
  // 2744 particles: the sample C(0) = <D^2> has relative sd sqrt(var(D^2) / N) / E[D^2] = 1.7%
  // and C(r) about 0.8%, so the ratio's sd is about 0.015; allow 3.3 of those.
  for (std::size_t b = 1; b < c.c.size(); ++b) EXPECT_NEAR(c.c[b], 0.75, 0.05) << b;
}
