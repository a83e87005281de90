// g(r) of an ideal gas in a bounded box is 1 after the boundary correction; the paper's g(r) of
// a lattice counts its neighbour shells (analysis/pair_correlation.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "analysis/pair_correlation.hpp"

using namespace granbeam;
using namespace granbeam::analysis;

namespace {
std::vector<Vec3> uniform_points(std::size_t n, const Vec3& lo, const Vec3& hi,
                                 std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> x(n);
  for (Vec3& p : x)
    p = {lo.x + (hi.x - lo.x) * u(rng), lo.y + (hi.y - lo.y) * u(rng),
         lo.z + (hi.z - lo.z) * u(rng)};
  return x;
}
}  // namespace

TEST(AnalysisPairCorrelation, IdealGasInBeamShapedBox_IsOneWithinStatisticalError) {
  // Beam-like aspect 10 x 2 x 1 and r up to half the thin side: most shells cross the boundary.
  const Vec3 lo{0, 0, 0}, hi{10, 2, 1};
  const auto x = uniform_points(6000, lo, hi, 3);
  PairCorrelationOptions opt;
  opt.r_max = 0.5;
  opt.bins = 25;
  const PairCorrelation g = pair_correlation(x, lo, hi, opt);
  double chi2 = 0.0;
  for (std::size_t b = 2; b < g.g.size(); ++b) {  // the first bins hold few pairs
    EXPECT_NEAR(g.g[b], 1.0, 4.0 * g.g_error[b]) << "r = " << g.r[b];
    chi2 += std::pow((g.g[b] - 1.0) / g.g_error[b], 2);
  }
  const double dof = static_cast<double>(g.g.size() - 2);
  // chi^2/dof of 23 degrees of freedom: mean 1, sd sqrt(2/23) = 0.29.
  EXPECT_LT(chi2 / dof, 1.0 + 4.0 * std::sqrt(2.0 / dof));
  EXPECT_GT(chi2 / dof, 1.0 - 3.0 * std::sqrt(2.0 / dof));
  // Without the correction the open boundary depletes the outer shells far beyond the noise.
  EXPECT_LT(g.g_uncorrected.back(), 1.0 - 20.0 * g.g_error.back());
}

TEST(AnalysisPairCorrelation, SimpleCubicLattice_HasNoPairsBelowTheSpacing) {
  std::vector<Vec3> x;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k) x.push_back({1.0 * i, 1.0 * j, 1.0 * k});
  PairCorrelationOptions opt;
  opt.r_max = 1.5;
  opt.bins = 15;
  const PairCorrelation g = pair_correlation(x, {0, 0, 0}, {7, 7, 7}, opt);
  for (std::size_t b = 0; b < 9; ++b) EXPECT_EQ(g.pairs[b], 0.0) << "bin " << b;  // r < 0.9
  // Bin [1.0, 1.1): each of the 3 axes has 7 * 8 * 8 nearest-neighbour pairs.
  EXPECT_EQ(g.pairs[10], 3.0 * 7 * 8 * 8);
}

namespace {
// FCC lattice of nearest-neighbour distance 1: n^3 cubic cells of edge sqrt(2), 4 sites each.
std::vector<Vec3> fcc_lattice(int n) {
  const double c = std::sqrt(2.0);
  const Vec3 basis[4] = {{0, 0, 0}, {0, 0.5, 0.5}, {0.5, 0, 0.5}, {0.5, 0.5, 0}};
  std::vector<Vec3> x;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (const Vec3& b : basis) x.push_back(Vec3{i + b.x, j + b.y, k + b.z} * c);
  return x;
}
}  // namespace

TEST(AnalysisPairCorrelation, PaperDefinition_OfFccLatticeCountsNeighbourShells) {
  // The site at the lattice's middle, grains of radius 0.3: the sphere of radius r cuts the
  // bodies of the shell at distance s_k when |s_k - r| < 0.3. FCC shells: distance sqrt(k),
  // k = 1..8, with 12, 6, 24, 12, 24, 8, 48, 6 sites.
  const auto x = fcc_lattice(6);
  const Vec3 middle = Vec3{3, 3, 3} * std::sqrt(2.0);
  std::vector<std::uint8_t> centre(x.size(), 0);
  std::size_t mid = x.size();
  for (std::size_t i = 0; i < x.size(); ++i)
    if (norm(x[i] - middle) < 1e-9) centre[i] = 1, mid = i;
  ASSERT_LT(mid, x.size());
  const std::vector<double> radius(x.size(), 0.3);
  const PaperPairCorrelation g = paper_pair_correlation(x, radius, 2.5, 25, centre);
  ASSERT_EQ(g.centres, 1u);
  EXPECT_NEAR(g.r_mean, 0.3, 1e-14);  // a sum of 864 equal radii
  const double mult[8] = {12, 6, 24, 12, 24, 8, 48, 6};
  for (std::size_t b = 0; b < g.r.size(); ++b) {
    double n = 0;
    for (int k = 0; k < 8; ++k)
      if (std::abs(std::sqrt(k + 1.0) - g.r[b]) < 0.3) n += mult[k];
    EXPECT_EQ(g.n_mean[b], n) << "r = " << g.r[b];
    EXPECT_NEAR(g.g[b], n / (4.0 * std::numbers::pi * std::pow(g.r[b] / g.r_mean, 2)), 1e-12);
  }
  // Readable values: nothing below 0.7; the first shell alone at r = 1.05; the first two at 1.25
  // (bodies, not centres: 1.25 lies between the shells at 1 and 1.414).
  EXPECT_EQ(g.n_mean[6], 0.0);    // r = 0.65
  EXPECT_EQ(g.n_mean[10], 12.0);  // r = 1.05
  EXPECT_EQ(g.n_mean[12], 18.0);  // r = 1.25
}

TEST(AnalysisPairCorrelation, PaperDefinition_OfIdealGasTendsToTwiceDensityTimesRadiusCubed) {
  // For uniform centres of density rho and radius R, E n_i(r) = rho (4 pi / 3) ((r + R)^3 -
  // (r - R)^3) = rho 4 pi (2 R r^2 + 2 R^3 / 3) for r > R, so g = rho R^2 (2 R + 2 R^3 / (3 r^2)):
  // 2 rho R^3 at large r, not 1. Centres farther than r_max + R from the box faces only.
  const Vec3 lo{0, 0, 0}, hi{10, 10, 10};
  const auto x = uniform_points(20000, lo, hi, 7);
  const double r = 0.1, rho = 20000 / 1000.0, r_max = 1.5;
  std::vector<std::uint8_t> centre(x.size(), 0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec3& p = x[i];
    const double m = std::min({p.x, p.y, p.z, 10 - p.x, 10 - p.y, 10 - p.z});
    centre[i] = m > r_max + r;
  }
  const PaperPairCorrelation g =
      paper_pair_correlation(x, std::vector<double>(x.size(), r), r_max, 15, centre);
  ASSERT_GT(g.centres, 5000u);  // (6.8 / 10)^3 of 20000
  for (std::size_t b = 2; b < g.r.size(); ++b) {
    const double expect = rho * r * r * (2 * r + 2 * r * r * r / (3 * g.r[b] * g.r[b]));
    const double n = g.n_mean[b] * g.centres;  // counts, about Poisson (pairs counted twice)
    EXPECT_NEAR(g.g[b], expect, 5.0 * expect * std::sqrt(2.0 / n)) << "r = " << g.r[b];
  }
}
