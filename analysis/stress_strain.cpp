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

double filter_samples(const std::vector<double>& epsilon, double filter_strain) {
  if (epsilon.size() < 2) return 0.0;
  const double per_sample =
      (epsilon.back() - epsilon.front()) / static_cast<double>(epsilon.size() - 1);
  return per_sample > 0.0 ? filter_strain / per_sample : 0.0;
}

StrengthResult ultimate_strength(const std::vector<double>& epsilon,
                                 const std::vector<double>& sigma, double filter_strain,
                                 double epsilon_rise) {
  if (epsilon.size() != sigma.size())
    throw std::invalid_argument("stress-strain: epsilon and sigma differ in length");
  if (!(filter_strain >= 0.0) || !std::isfinite(filter_strain))
    throw std::invalid_argument("stress-strain: the filter width must be a finite strain >= 0");
  StrengthResult r;
  r.filter_strain = filter_strain;
  const double width = filter_samples(epsilon, filter_strain);
  r.filter_width = width;
  r.epsilon_smooth = gaussian_smooth(epsilon, width);
  r.sigma_smooth = gaussian_smooth(sigma, width);
  r.slope = gaussian_smooth(derivative(r.epsilon_smooth, r.sigma_smooth), width);
  r.curvature = derivative(r.epsilon_smooth, r.slope);
  const std::size_t n = epsilon.size();
  const double edge_samples = std::ceil(3.0 * width);
  if (!(edge_samples < static_cast<double>(n))) return r;  // the filter spans the whole curve
  const auto edge = static_cast<std::size_t>(edge_samples);
  const std::vector<double>& e = r.epsilon_smooth;
  const std::vector<double>& c = r.curvature;
  // The filter spreads one sample over +-3 sd: a lone feature (a rearrangement, one swing of a
  // ringing) gives sigma'' lobes up to that wide, so a turn must outlast it.
  const double persist = kPersistenceWidths * filter_strain;
  r.persistence_strain = persist;
  // Scan the valid range for runs of one sign; a negative run at least `persist` long followed
  // by a non-negative run at least `persist` long is the turning point.
  bool concave = false;           // a persistent negative run has been seen
  std::size_t negative_from = 0;  // first sample of the current negative run
  bool in_negative = false;
  for (std::size_t k = edge; k + edge < n; ++k) {
    if (!(e[k] > epsilon_rise)) continue;
    if (c[k] < 0.0) {
      if (!in_negative) in_negative = true, negative_from = k;
      if (e[k] - e[negative_from] >= persist) concave = true;
      continue;
    }
    if (!in_negative) continue;
    in_negative = false;
    if (!concave) continue;  // a short negative dip inside a convex stretch: not a turn
    // Candidate crossing between k-1 (negative) and k: does sigma'' stay >= 0 long enough?
    std::size_t j = k;
    while (j + edge < n && c[j] >= 0.0 && e[j] - e[k] < persist) ++j;
    const bool persists = j + edge < n && c[j] >= 0.0;
    if (!persists) {
      if (j + edge >= n) break;  // the curve ends before the turn can be confirmed
      ++r.wiggles;               // sigma'' went negative again: a wiggle inside the concave stretch
      continue;
    }
    const double c0 = c[k - 1];
    const double t = c0 < 0.0 ? c0 / (c0 - c[k]) : 1.0;
    r.found = true;
    r.index = k;
    r.strain = e[k - 1] + t * (e[k] - e[k - 1]);
    r.strength = r.sigma_smooth[k - 1] + t * (r.sigma_smooth[k] - r.sigma_smooth[k - 1]);
    break;
  }
  return r;
}

}  // namespace granbeam::analysis
