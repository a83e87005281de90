#pragma once
// Y_b(mu_p) = (Y0 - Yinf) exp(-a mu_p) + Yinf (docs/physics.md, "Analysis definitions"): variable
// projection for a start, then Levenberg-Marquardt on all three parameters.
#include <array>
#include <cstddef>
#include <vector>

namespace granbeam::analysis {

struct ExponentialFit {
  double y0 = 0.0, y_inf = 0.0, rate = 0.0;  // Y0, Yinf (units of y), a (units of 1/mu)
  double y0_stderr = 0.0, y_inf_stderr = 0.0, rate_stderr = 0.0;
  std::array<std::array<double, 3>, 3> covariance{};  // order (Y0, Yinf, a)
  double rss = 0.0;                                   // residual sum of squares
  std::size_t points = 0;
  int lm_status = 0;  // Eigen LevenbergMarquardt status code
  // The decay is resolved only when the data sample it. If exp(-a (m2 - m1)) < 1/100 between the
  // two smallest distinct mu (m1 < m2), every point but those at m1 lies on the plateau: the fit
  // is a step, a is only bounded below (by ln(100) / (m2 - m1)) and Y0 is one point's
  // extrapolation to mu = 0, its covariance singular. Then rate_resolved is false.
  bool rate_resolved = true;
  double rate_lower_bound = 0.0;           // ln(100) / (m2 - m1), when not resolved
  double mu_first = 0.0, mu_second = 0.0;  // m1, m2
};

// Model value at mu.
double exponential_model(double y0, double y_inf, double rate, double mu);

// Least-squares fit of y(mu) with unit weights. The covariance is s^2 (J^T J)^-1 with
// s^2 = rss / (n - 3), J the model's Jacobian at the optimum. Throws std::invalid_argument for
// fewer than 4 points or fewer than 3 distinct mu.
ExponentialFit fit_exponential(const std::vector<double>& mu, const std::vector<double>& y);

}  // namespace granbeam::analysis
