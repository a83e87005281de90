// A bending run's curve, its first loading branch and E_b, Y_b of that branch
// (analysis/bending_curve.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "analysis/bending_curve.hpp"

using namespace granbeam::analysis;

namespace {
// sigma = E eps - B (tanh((eps - ec)/w) + tanh(ec/w)): the inflection (sigma'' from - to +), and
// so Y_b, is at eps = ec exactly (tests/unit/test_analysis_stress_strain.cpp).
constexpr double kE = 5e6, kB = 2e4, kEc = 0.01, kW = 0.002, kH = 1e-4;
double tanh_curve(double e) {
  return kE * e - kB * (std::tanh((e - kEc) / kW) + std::tanh(kEc / kW));
}
}  // namespace

TEST(AnalysisBendingCurve, FirstLoadingBranch_EndsAtTheFirstNegativeDirection) {
  EXPECT_EQ(first_loading_branch({1, 1, 1, -1, -1, 1}), 3u);
  EXPECT_EQ(first_loading_branch({1, 1, 0, 1}), 4u);  // 0 (a pause) is not unloading
  EXPECT_EQ(first_loading_branch({-1, 1}), 0u);
  EXPECT_EQ(first_loading_branch({}), 0u);
}

TEST(AnalysisBendingCurve, CyclicCurve_FitsEbAndFindsYbOnTheFirstBranchOnly) {
  // 301 loading samples of the tanh curve to eps = 0.03, then unloading along the secant back to
  // eps = 0 (slope ~3.7e6 Pa, not E): its 20 samples below eps_max would pull E_b towards it.
  std::vector<double> eps, sig, dir;
  for (int k = 0; k <= 300; ++k) eps.push_back(kH * k), sig.push_back(tanh_curve(kH * k));
  dir.assign(eps.size(), 1.0);
  const double top = tanh_curve(300 * kH);
  for (int k = 1; k <= 300; ++k) {
    const double e = 300 * kH - kH * k;
    eps.push_back(e), sig.push_back(top * e / (300 * kH)), dir.push_back(-1.0);
  }
  const BendingCurve c = analyse_curve(eps, sig, dir, {5.0 * kH, 0.002});
  EXPECT_EQ(c.branch, 301u);
  EXPECT_EQ(c.epsilon.size(), 601u);   // the whole curve is kept for the table
  EXPECT_EQ(c.stiffness.points, 21u);  // eps = 0 .. 0.002 of the loading branch
  EXPECT_EQ(c.strength.sigma_smooth.size(), 301u);
  // A least-squares slope is a positively weighted mean of the curve's slope over the range,
  // E - (B/w) sech^2((eps - ec)/w) for (eps - ec)/w in [-5, -4].
  const double s4 = 1.0 / std::pow(std::cosh(4.0), 2), s5 = 1.0 / std::pow(std::cosh(5.0), 2);
  EXPECT_GT(c.stiffness.modulus, kE - kB / kW * s4);
  EXPECT_LT(c.stiffness.modulus, kE - kB / kW * s5);
  ASSERT_TRUE(c.strength.found);
  EXPECT_NEAR(c.epsilon_y(), kEc, 0.05 * kH);  // interpolation between samples only
  EXPECT_NEAR(c.yb(), tanh_curve(kEc), 1e-4 * tanh_curve(kEc));
}

TEST(AnalysisBendingCurve, NoDirection_IsAllLoading_AndNoYbGivesNaN) {
  std::vector<double> eps, sig;
  for (int k = 0; k <= 100; ++k) eps.push_back(kH * k), sig.push_back(2e6 * kH * k);
  const BendingCurve c = analyse_curve(eps, sig, {}, {5.0 * kH, 0.002});
  EXPECT_EQ(c.branch, 101u);
  EXPECT_NEAR(c.stiffness.modulus, 2e6, 2e6 * 1e-12);  // a straight line: exact
  EXPECT_FALSE(c.strength.found);                      // no inflection on a line
  EXPECT_TRUE(std::isnan(c.yb()));
  EXPECT_TRUE(std::isnan(c.epsilon_y()));
}

TEST(AnalysisBendingCurve, MismatchedSeriesOrNoSamplesToFit_Throw) {
  EXPECT_THROW(analyse_curve({0.0, 1e-4}, {0.0}, {}, {}), std::invalid_argument);
  EXPECT_THROW(analyse_curve({0.0, 1e-4}, {0.0, 1.0}, {1.0}, {}), std::invalid_argument);
  // Unloading from the first sample: no branch to fit E_b on.
  EXPECT_THROW(analyse_curve({0.0, 1e-4, 2e-4}, {0.0, 1.0, 2.0}, {-1, -1, -1}, {}),
               std::invalid_argument);
}
