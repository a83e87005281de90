// E_b and Y_b from stress-strain curves with known answers (analysis/stress_strain.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/stress_strain.hpp"

using namespace granbeam::analysis;

namespace {
// sigma = E eps - B (tanh((eps - ec)/w) + tanh(ec/w)): sigma'' = (2B/w^2) tanh(u) sech^2(u) is
// negative below ec and positive above, so the inflection (- to +) is at eps = ec exactly.
constexpr double kE = 5e6, kB = 2e4, kEc = 0.01, kW = 0.002;
double tanh_curve(double e) {
  return kE * e - kB * (std::tanh((e - kEc) / kW) + std::tanh(kEc / kW));
}
}  // namespace

TEST(AnalysisStressStrain, Stiffness_OfStraightLine_IsExact) {
  std::vector<double> eps, sig;
  for (int k = 0; k <= 100; ++k) eps.push_back(1e-4 * k), sig.push_back(3.2e6 * 1e-4 * k + 50.0);
  const StiffnessFit f = fit_stiffness(eps, sig, 0.002);
  EXPECT_EQ(f.points, 21u);  // eps = 0 .. 0.002 in steps of 1e-4
  EXPECT_NEAR(f.modulus, 3.2e6, 3.2e6 * 1e-12);
  EXPECT_NEAR(f.intercept, 50.0, 1e-8);
  EXPECT_NEAR(f.modulus_stderr, 0.0, 1e-3);
}

TEST(AnalysisStressStrain, Stiffness_IgnoresSamplesAboveEpsilonMax) {
  std::vector<double> eps, sig;
  for (int k = 0; k <= 100; ++k) {
    const double e = 1e-4 * k;
    eps.push_back(e), sig.push_back(e <= 0.002 ? 1e6 * e : 2000.0);  // plateau after 0.002
  }
  EXPECT_NEAR(fit_stiffness(eps, sig, 0.002).modulus, 1e6, 1e-6);
  EXPECT_THROW(fit_stiffness({0.01, 0.02}, {1.0, 2.0}, 0.002), std::invalid_argument);
}

TEST(AnalysisStressStrain, GaussianSmooth_KeepsLinesAndConstants) {
  // A symmetric normalised kernel reproduces linear data away from the ends exactly.
  std::vector<double> v;
  for (int k = 0; k < 50; ++k) v.push_back(2.0 + 0.5 * k);
  const auto s = gaussian_smooth(v, 3.0);
  for (int k = 9; k < 41; ++k) EXPECT_NEAR(s[k], v[k], 1e-12);
}

TEST(AnalysisStressStrain, UltimateStrength_FindsInflectionOfTanhCurve) {
  std::vector<double> eps, sig;
  const double h = 1e-4;
  for (int k = 0; k <= 300; ++k) eps.push_back(h * k), sig.push_back(tanh_curve(h * k));
  const StrengthResult r = ultimate_strength(eps, sig, 5.0, 0.002);
  ASSERT_TRUE(r.found);
  // The curvature is odd about ec and the kernel symmetric, so smoothing does not move the
  // crossing; what is left is the linear interpolation between samples (<< h).
  EXPECT_NEAR(r.strain, kEc, 0.05 * h);
  // At the inflection sigma'' = sigma'''' = 0: the smoothing bias of sigma is O(width^6).
  EXPECT_NEAR(r.strength, tanh_curve(kEc), 1e-4 * tanh_curve(kEc));
  EXPECT_EQ(r.filter_width, 5.0);
}

TEST(AnalysisStressStrain, UltimateStrength_OfNoisyTanhCurve_WithinOneFilterWidth) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 20.0);  // Pa, 0.05% of the peak stress
  std::vector<double> eps, sig;
  const double h = 1e-4;
  for (int k = 0; k <= 300; ++k)
    eps.push_back(h * k), sig.push_back(tanh_curve(h * k) + noise(rng));
  const double width = 10.0;  // samples
  const StrengthResult r = ultimate_strength(eps, sig, width, 0.002);
  ASSERT_TRUE(r.found);
  // The filter resolves features no finer than its width (width * h in strain).
  EXPECT_NEAR(r.strain, kEc, width * h);
  const double slope_max = std::abs(kE - kB / kW);  // |sigma'| bounds the error in sigma
  EXPECT_NEAR(r.strength, tanh_curve(kEc), slope_max * width * h);
}

TEST(AnalysisStressStrain, UltimateStrength_NotFound_ForConcaveSaturatingCurve) {
  // sigma = Y tanh(eps / e0) has sigma'' < 0 everywhere: no negative-to-positive crossing.
  std::vector<double> eps, sig;
  for (int k = 0; k <= 300; ++k)
    eps.push_back(1e-4 * k), sig.push_back(5e4 * std::tanh(1e-4 * k / 0.005));
  EXPECT_FALSE(ultimate_strength(eps, sig, 5.0, 0.002).found);
}
