// The Y_b(mu_p) exponential fit recovers known parameters and honest standard errors
// (analysis/strength_fit.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/strength_fit.hpp"

using namespace granbeam::analysis;

namespace {
constexpr double kY0 = 40e3, kYinf = 120e3, kRate = 4.0, kNoise = 1.5e3;  // Pa, Pa, 1, Pa
std::vector<double> mus() {
  std::vector<double> m;
  for (int k = 0; k < 12; ++k) m.push_back(0.05 + 0.08 * k);  // 0.05 .. 0.93
  return m;
}
std::vector<double> noisy(const std::vector<double>& mu, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, kNoise);
  std::vector<double> y;
  for (double m : mu) y.push_back(exponential_model(kY0, kYinf, kRate, m) + n(rng));
  return y;
}
}  // namespace

TEST(AnalysisStrengthFit, ExactData_RecoversParameters) {
  const auto mu = mus();
  std::vector<double> y;
  for (double m : mu) y.push_back(exponential_model(kY0, kYinf, kRate, m));
  const ExponentialFit f = fit_exponential(mu, y);
  EXPECT_NEAR(f.y0, kY0, 1e-6 * kY0);
  EXPECT_NEAR(f.y_inf, kYinf, 1e-6 * kYinf);
  EXPECT_NEAR(f.rate, kRate, 1e-6 * kRate);
  EXPECT_LT(f.rss, 1e-6);
  EXPECT_TRUE(f.rate_resolved);  // a (mu_2 - mu_1) = 0.32, far below ln 100
}

TEST(AnalysisStrengthFit, StepData_ReportsTheRateAsUnresolvedWithItsLowerBound) {
  // Y_b jumps between the first two mu_p and stays flat: any a above ln(100)/0.3 fits as well, so
  // the fit must say the decay is not resolved (instead of printing a huge a and Y0).
  const std::vector<double> mu = {0.3, 0.6, 0.9, 1.2}, y = {10e3, 50e3, 50.4e3, 49.8e3};
  const ExponentialFit f = fit_exponential(mu, y);
  EXPECT_FALSE(f.rate_resolved);
  EXPECT_DOUBLE_EQ(f.rate_lower_bound, std::log(100.0) / 0.3);
  EXPECT_DOUBLE_EQ(f.mu_first, 0.3);
  EXPECT_DOUBLE_EQ(f.mu_second, 0.6);
  // The plateau is still measured: Yinf is the mean of the three flat points to within their
  // spread (the step leaves a residual of at most exp(-ln 100) of the jump on them).
  EXPECT_NEAR(f.y_inf, (50e3 + 50.4e3 + 49.8e3) / 3.0, 0.5e3);
}

TEST(AnalysisStrengthFit, NoisyData_WithinThreeStandardErrors) {
  std::mt19937_64 rng(11);
  const auto mu = mus();
  const ExponentialFit f = fit_exponential(mu, noisy(mu, rng));
  // Each check fails by chance with probability 0.3% for a Gaussian estimate.
  EXPECT_NEAR(f.y0, kY0, 3.0 * f.y0_stderr);
  EXPECT_NEAR(f.y_inf, kYinf, 3.0 * f.y_inf_stderr);
  EXPECT_NEAR(f.rate, kRate, 3.0 * f.rate_stderr);
  EXPECT_GT(f.y0_stderr, 0.0);
}

TEST(AnalysisStrengthFit, StandardErrors_MatchMonteCarloSpread) {
  // 400 noisy realisations: the spread of the estimates against the mean reported standard error,
  // and the coverage of +-2 standard errors (95.4% for a Gaussian estimate; the binomial spread
  // over 400 trials is 1%, the t-distribution with 9 degrees of freedom covers 92.4%).
  std::mt19937_64 rng(12345);
  const auto mu = mus();
  const int trials = 400;
  double s[3] = {0, 0, 0}, s2[3] = {0, 0, 0}, se[3] = {0, 0, 0};
  int covered[3] = {0, 0, 0};
  const double truth[3] = {kY0, kYinf, kRate};
  for (int t = 0; t < trials; ++t) {
    const ExponentialFit f = fit_exponential(mu, noisy(mu, rng));
    const double p[3] = {f.y0, f.y_inf, f.rate},
                 e[3] = {f.y0_stderr, f.y_inf_stderr, f.rate_stderr};
    for (int k = 0; k < 3; ++k) {
      s[k] += p[k], s2[k] += p[k] * p[k], se[k] += e[k];
      covered[k] += std::abs(p[k] - truth[k]) <= 2.0 * e[k];
    }
  }
  for (int k = 0; k < 3; ++k) {
    const double mean = s[k] / trials, sd = std::sqrt(s2[k] / trials - mean * mean);
    const double ratio = (se[k] / trials) / sd;
    // Factor 1.25: the sample sd of 400 trials is known to 3.5%, and the linearised covariance of
    // a mildly nonlinear model is biased by a few percent at this noise level.
    EXPECT_GT(ratio, 0.8) << "parameter " << k;
    EXPECT_LT(ratio, 1.25) << "parameter " << k;
    EXPECT_GT(covered[k], 0.88 * trials) << "parameter " << k;
    EXPECT_LT(covered[k], 0.99 * trials) << "parameter " << k;
    EXPECT_NEAR(mean, truth[k], 4.0 * sd / std::sqrt(trials) + 0.02 * sd) << "parameter " << k;
  }
}

TEST(AnalysisStrengthFit, RejectsTooFewPoints) {
  EXPECT_THROW(fit_exponential({0.1, 0.2, 0.3}, {1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(fit_exponential({0.1, 0.1, 0.2, 0.2}, {1, 2, 3, 4}), std::invalid_argument);
}
