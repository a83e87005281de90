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
  const StrengthResult r = ultimate_strength(eps, sig, 5.0 * h, 0.002);
  ASSERT_TRUE(r.found);
  // The curvature is odd about ec and the kernel symmetric, so smoothing does not move the
  // crossing; what is left is the linear interpolation between samples (<< h).
  EXPECT_NEAR(r.strain, kEc, 0.05 * h);
  // At the inflection sigma'' = sigma'''' = 0: the smoothing bias of sigma is O(width^6).
  EXPECT_NEAR(r.strength, tanh_curve(kEc), 1e-4 * tanh_curve(kEc));
  // A strain width of 5 h is 5 samples of this curve.
  EXPECT_NEAR(r.filter_width, 5.0, 1e-9);
  EXPECT_EQ(r.filter_strain, 5.0 * h);
  EXPECT_EQ(r.wiggles, 0u);
}

TEST(AnalysisStressStrain, UltimateStrength_OfNoisyTanhCurve_WithinOneFilterWidth) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 20.0);  // Pa, 0.05% of the peak stress
  std::vector<double> eps, sig;
  const double h = 1e-4;
  for (int k = 0; k <= 300; ++k)
    eps.push_back(h * k), sig.push_back(tanh_curve(h * k) + noise(rng));
  const double width = 10.0;  // samples
  const StrengthResult r = ultimate_strength(eps, sig, width * h, 0.002);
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
  EXPECT_FALSE(ultimate_strength(eps, sig, 5.0e-4, 0.002).found);
}

namespace {
// A softening curve with its turning point at eps = 0.03 (the tanh form above, scaled to the
// quick beam: E_b 8 MPa, plateau over +-0.006), sampled every 1e-4 up to 0.08.
constexpr double kE2 = 8e6, kB2 = 2.4e4, kEc2 = 0.03, kW2 = 0.006, kH2 = 1e-4;
double beam_curve(double e) {
  return kE2 * e - kB2 * (std::tanh((e - kEc2) / kW2) + std::tanh(kEc2 / kW2));
}
}  // namespace

TEST(AnalysisStressStrain, UltimateStrength_SkipsAWiggleThatRevertsWithinTheFilterWidth) {
  // The shape of the measured beams: the tangent modulus falls steadily from 8 MPa, then rises
  // again, sigma'' = -C tanh((ec - eps) / d) (odd about ec: the turning point is ec exactly),
  // integrated with the trapezoidal rule. On it, a stress step of 2 kPa over ~0.001 at
  // eps = 0.012 (a rearrangement) makes sigma'' positive for less than the persistence span.
  const double c = 2.0e8, ec = 0.03, d = 0.003;
  std::vector<double> eps{0.0}, sig{0.0};
  double slope = 8.0e6;
  for (int k = 1; k <= 800; ++k) {
    const double e0 = kH2 * (k - 1), e1 = kH2 * k;
    const double c0 = -c * std::tanh((ec - e0) / d), c1 = -c * std::tanh((ec - e1) / d);
    const double s1 = slope + 0.5 * (c0 + c1) * kH2;
    sig.push_back(sig.back() + 0.5 * (slope + s1) * kH2), eps.push_back(e1);
    slope = s1;
  }
  for (std::size_t k = 0; k < eps.size(); ++k)
    sig[k] += 1000.0 * (1.0 + std::tanh((eps[k] - 0.012) / 0.0005));
  const double width = 1.0e-3;
  const StrengthResult r = ultimate_strength(eps, sig, width, 0.002);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.wiggles, 1u);
  // The smoothed curve's turning point stays at ec to within the filter width.
  EXPECT_NEAR(r.strain, ec, width);
  // Without the persistence requirement the first crossing would be the step's: check that the
  // step does make sigma'' change sign (so this test fails for the rule without it).
  bool early_crossing = false;
  for (std::size_t k = 1; k < eps.size(); ++k)
    if (r.epsilon_smooth[k] > 0.008 && r.epsilon_smooth[k] < 0.016 && r.curvature[k - 1] < 0.0 &&
        r.curvature[k] >= 0.0)
      early_crossing = true;
  EXPECT_TRUE(early_crossing);
}

TEST(AnalysisStressStrain, UltimateStrength_OfRingingNoisyCurve_FindsTheTurnWithinTheFilterWidth) {
  // The quick beam's measured artefacts before the loading ramp: a ringing of 2.4 kPa rms with a
  // period of 0.005 in strain, and noise of 300 Pa per sample. A filter of sd 0.002 damps the
  // ringing in sigma'' by exp(-2 pi^2 (0.002/0.005)^2) (x (2 pi / 0.005)^2 / sigma''-scale), so
  // only a persistent turn is left.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 300.0);
  std::vector<double> eps, sig;
  for (int k = 0; k <= 800; ++k) {
    const double e = kH2 * k;
    eps.push_back(e);
    sig.push_back(beam_curve(e) + 2400.0 * std::sqrt(2.0) * std::sin(2.0 * M_PI * e / 0.005) +
                  noise(rng));
  }
  const double width = 2.0e-3;
  const StrengthResult r = ultimate_strength(eps, sig, width, 0.002);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.strain, kEc2, width);
  const double slope_max = std::abs(kE2 - kB2 / kW2);
  EXPECT_NEAR(r.strength, beam_curve(kEc2), slope_max * width);
  // The same curve with the narrow filter of 5 samples (0.0005) sees the ringing as turns.
  const StrengthResult narrow = ultimate_strength(eps, sig, 5.0e-4, 0.002);
  EXPECT_TRUE(!narrow.found || std::abs(narrow.strain - kEc2) > width);
}

TEST(AnalysisStressStrain, UltimateStrength_TurnTooCloseToTheEnd_IsNotReported) {
  // The turning point at 0.03 with the curve ending at 0.034: the convex stretch after the
  // crossing (0.004) is shorter than 3 widths of edge plus one width of persistence.
  std::vector<double> eps, sig;
  for (int k = 0; k <= 340; ++k) eps.push_back(kH2 * k), sig.push_back(beam_curve(kH2 * k));
  EXPECT_FALSE(ultimate_strength(eps, sig, 1.0e-3, 0.002).found);
  // The full curve has it.
  for (int k = 341; k <= 800; ++k) eps.push_back(kH2 * k), sig.push_back(beam_curve(kH2 * k));
  EXPECT_TRUE(ultimate_strength(eps, sig, 1.0e-3, 0.002).found);
}

TEST(AnalysisStressStrain, UltimateStrength_RejectsANonFiniteFilterWidth) {
  const std::vector<double> eps{0.0, 0.001, 0.002}, sig{0.0, 1.0, 2.0};
  EXPECT_THROW(ultimate_strength(eps, sig, std::nan(""), 0.002), std::invalid_argument);
  EXPECT_THROW(ultimate_strength(eps, sig, -1.0, 0.002), std::invalid_argument);
}
