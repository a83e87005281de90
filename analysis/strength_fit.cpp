#include "analysis/strength_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <set>
#include <stdexcept>
#include <unsupported/Eigen/NonLinearOptimization>

namespace granbeam::analysis {

double exponential_model(double y0, double y_inf, double rate, double mu) {
  return (y0 - y_inf) * std::exp(-rate * mu) + y_inf;
}

namespace {

// For fixed a the model is linear in (Y0, Yinf): y = Y0 e + Yinf (1 - e), e = exp(-a mu).
struct LinearSolve {
  double y0, y_inf, rss;
};

LinearSolve solve_linear(const std::vector<double>& mu, const std::vector<double>& y, double a) {
  const auto n = static_cast<Eigen::Index>(mu.size());
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd b(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double e = std::exp(-a * mu[static_cast<std::size_t>(k)]);
    A(k, 0) = e;
    A(k, 1) = 1.0 - e;
    b(k) = y[static_cast<std::size_t>(k)];
  }
  const Eigen::Vector2d p = A.colPivHouseholderQr().solve(b);
  return {p(0), p(1), (A * p - b).squaredNorm()};
}

// Residuals f_k = model(mu_k) - y_k and their Jacobian for Eigen's LevenbergMarquardt.
struct Residuals {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  const std::vector<double>& mu;
  const std::vector<double>& y;
  int inputs() const { return 3; }
  int values() const { return static_cast<int>(mu.size()); }
  int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& f) const {
    for (std::size_t k = 0; k < mu.size(); ++k)
      f(static_cast<Eigen::Index>(k)) = exponential_model(p(0), p(1), p(2), mu[k]) - y[k];
    return 0;
  }
  int df(const Eigen::VectorXd& p, Eigen::MatrixXd& J) const {
    for (std::size_t k = 0; k < mu.size(); ++k) {
      const auto r = static_cast<Eigen::Index>(k);
      const double e = std::exp(-p(2) * mu[k]);
      J(r, 0) = e;
      J(r, 1) = 1.0 - e;
      J(r, 2) = -(p(0) - p(1)) * mu[k] * e;
    }
    return 0;
  }
};

}  // namespace

ExponentialFit fit_exponential(const std::vector<double>& mu, const std::vector<double>& y) {
  if (mu.size() != y.size()) throw std::invalid_argument("exponential fit: mu and y differ");
  if (mu.size() < 4) throw std::invalid_argument("exponential fit: needs at least 4 points");
  if (std::set<double>(mu.begin(), mu.end()).size() < 3)
    throw std::invalid_argument("exponential fit: needs at least 3 distinct mu values");
  const auto [lo, hi] = std::minmax_element(mu.begin(), mu.end());
  const double span = *hi - *lo;

  // Variable projection: scan a on a log grid from 0.01/span to 100/span, keep the least rss.
  double best_a = 1.0 / span, best_rss = INFINITY;
  const int grid = 400;
  for (int k = 0; k <= grid; ++k) {
    const double a = std::pow(10.0, -2.0 + 4.0 * k / grid) / span;
    const LinearSolve s = solve_linear(mu, y, a);
    if (s.rss < best_rss) best_rss = s.rss, best_a = a;
  }
  const LinearSolve start = solve_linear(mu, y, best_a);

  Residuals fun{mu, y};
  Eigen::VectorXd p(3);
  p << start.y0, start.y_inf, best_a;
  Eigen::LevenbergMarquardt<Residuals> lm(fun);
  lm.parameters.xtol = 1e-14;
  lm.parameters.ftol = 1e-14;
  lm.parameters.maxfev = 2000;
  const auto status = lm.minimize(p);

  ExponentialFit f;
  f.y0 = p(0), f.y_inf = p(1), f.rate = p(2);
  f.lm_status = static_cast<int>(status);
  f.points = mu.size();
  Eigen::VectorXd r(static_cast<Eigen::Index>(mu.size()));
  fun(p, r);
  f.rss = r.squaredNorm();
  Eigen::MatrixXd J(static_cast<Eigen::Index>(mu.size()), 3);
  fun.df(p, J);
  const double s2 = f.rss / static_cast<double>(mu.size() - 3);
  const Eigen::Matrix3d cov = s2 * (J.transpose() * J).inverse();
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) f.covariance[a][b] = cov(a, b);
  f.y0_stderr = std::sqrt(cov(0, 0));
  f.y_inf_stderr = std::sqrt(cov(1, 1));
  f.rate_stderr = std::sqrt(cov(2, 2));
  const std::set<double> distinct(mu.begin(), mu.end());
  f.mu_first = *distinct.begin();
  f.mu_second = *std::next(distinct.begin());
  const double gap = f.mu_second - f.mu_first;
  f.rate_resolved = std::isfinite(f.rate) && f.rate * gap < std::log(100.0);
  if (!f.rate_resolved) f.rate_lower_bound = std::log(100.0) / gap;
  return f;
}

}  // namespace granbeam::analysis
