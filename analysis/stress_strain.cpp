#include "analysis/stress_strain.hpp"

#include <cmath>
#include <stdexcept>

namespace granbeam::analysis {

StiffnessFit fit_stiffness(const std::vector<double>& epsilon, const std::vector<double>& sigma,
                           double epsilon_max) {
  if (epsilon.size() != sigma.size())
    throw std::invalid_argument("stress-strain: epsilon and sigma differ in length");
  // Centred sums keep the normal equations well conditioned.
  double n = 0.0, mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < epsilon.size(); ++k)
    if (epsilon[k] <= epsilon_max) n += 1.0, mx += epsilon[k], my += sigma[k];
  if (n < 2.0)
    throw std::invalid_argument("stress-strain: fewer than 2 samples with epsilon <= epsilon_max");
  mx /= n, my /= n;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < epsilon.size(); ++k)
    if (epsilon[k] <= epsilon_max) {
      sxx += (epsilon[k] - mx) * (epsilon[k] - mx);
      sxy += (epsilon[k] - mx) * (sigma[k] - my);
    }
  if (!(sxx > 0.0)) throw std::invalid_argument("stress-strain: no strain range to fit E_b over");
  StiffnessFit f;
  f.modulus = sxy / sxx;
  f.intercept = my - f.modulus * mx;
  f.points = static_cast<std::size_t>(n);
  double rss = 0.0;
  for (std::size_t k = 0; k < epsilon.size(); ++k)
    if (epsilon[k] <= epsilon_max) {
      const double r = sigma[k] - f.intercept - f.modulus * epsilon[k];
      rss += r * r;
    }
  f.modulus_stderr = n > 2.0 ? std::sqrt(rss / (n - 2.0) / sxx) : 0.0;
  return f;
}

std::vector<double> gaussian_smooth(const std::vector<double>& v, double width) {
  if (!(width > 0.0)) return v;
  const long half = static_cast<long>(std::ceil(3.0 * width));
  const long n = static_cast<long>(v.size());
  std::vector<double> kernel(static_cast<std::size_t>(half) + 1);
  for (long k = 0; k <= half; ++k)
    kernel[static_cast<std::size_t>(k)] = std::exp(-0.5 * (k / width) * (k / width));
  std::vector<double> out(v.size());
  for (long i = 0; i < n; ++i) {
    double s = 0.0, w = 0.0;
    for (long k = std::max(0L, i - half); k <= std::min(n - 1, i + half); ++k) {
      const double g = kernel[static_cast<std::size_t>(std::labs(k - i))];
      s += g * v[static_cast<std::size_t>(k)];
      w += g;
    }
    out[static_cast<std::size_t>(i)] = s / w;
  }
  return out;
}

std::vector<double> derivative(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (y.size() != n) throw std::invalid_argument("derivative: x and y differ in length");
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  auto slope = [&](std::size_t a, std::size_t b) {
    const double dx = x[b] - x[a];
    return dx != 0.0 ? (y[b] - y[a]) / dx : 0.0;
  };
  d[0] = slope(0, 1);
  d[n - 1] = slope(n - 2, n - 1);
  for (std::size_t k = 1; k + 1 < n; ++k) d[k] = slope(k - 1, k + 1);
  return d;
}

StrengthResult ultimate_strength(const std::vector<double>& epsilon,
                                 const std::vector<double>& sigma, double filter_width,
                                 double epsilon_rise) {
  if (epsilon.size() != sigma.size())
    throw std::invalid_argument("stress-strain: epsilon and sigma differ in length");
  StrengthResult r;
  r.filter_width = filter_width;
  r.epsilon_smooth = gaussian_smooth(epsilon, filter_width);
  r.sigma_smooth = gaussian_smooth(sigma, filter_width);
  r.slope = gaussian_smooth(derivative(r.epsilon_smooth, r.sigma_smooth), filter_width);
  r.curvature = derivative(r.epsilon_smooth, r.slope);
  const std::size_t n = epsilon.size();
  const auto edge = static_cast<std::size_t>(std::ceil(3.0 * filter_width));
  bool seen_negative = false;
  for (std::size_t k = edge; k + edge < n; ++k) {
    if (!(r.epsilon_smooth[k] > epsilon_rise)) continue;
    const double c = r.curvature[k];
    if (c < 0.0) {
      seen_negative = true;
    } else if (seen_negative && k > 0) {
      // Linear interpolation between sample k-1 (negative) and k (non-negative).
      const double c0 = r.curvature[k - 1];
      const double t = c0 < 0.0 ? c0 / (c0 - c) : 1.0;
      r.found = true;
      r.index = k;
      r.strain = r.epsilon_smooth[k - 1] + t * (r.epsilon_smooth[k] - r.epsilon_smooth[k - 1]);
      r.strength = r.sigma_smooth[k - 1] + t * (r.sigma_smooth[k] - r.sigma_smooth[k - 1]);
      break;
    }
  }
  return r;
}

}  // namespace granbeam::analysis
