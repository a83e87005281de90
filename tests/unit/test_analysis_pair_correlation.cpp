// g(r) of an ideal gas in a bounded box is 1 after the boundary correction
// (analysis/pair_correlation.hpp).
#include <gtest/gtest.h>

#include <cmath>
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
