#include "analysis/pair_correlation.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "analysis/pairs.hpp"

namespace granbeam::analysis {

PairCorrelation pair_correlation(const std::vector<Vec3>& points, const Vec3& lo, const Vec3& hi,
                                 const PairCorrelationOptions& opt) {
  if (!(opt.r_max > 0.0) || opt.bins < 1)
    throw std::invalid_argument("pair correlation: r_max and bins must be positive");
  if (points.size() < 2) throw std::invalid_argument("pair correlation: needs 2 or more points");
  const Vec3 size = hi - lo;
  if (!(size.x > 0.0 && size.y > 0.0 && size.z > 0.0))
    throw std::invalid_argument("pair correlation: empty domain");
  const double volume = size.x * size.y * size.z;
  const double n = static_cast<double>(points.size());
  const double dr = opt.r_max / opt.bins;
  const auto nb = static_cast<std::size_t>(opt.bins);

  // Data-data pairs (unordered).
  std::vector<double> dd(nb, 0.0), rr(nb, 0.0);
  for (const PointPair& p : pairs_within(points, opt.r_max))
    dd[std::min(nb - 1, static_cast<std::size_t>(p.distance / dr))] += 1.0;

  // Data-random pairs: for centre i, the expected count in a shell is N_R |shell cap domain| / V,
  // so DR measures the shell volume inside the domain around the actual centres.
  const auto n_random = static_cast<std::size_t>(std::ceil(opt.random_factor * n));
  std::mt19937_64 rng(opt.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> random(n_random);
  for (Vec3& q : random)
    q = {lo.x + size.x * u(rng), lo.y + size.y * u(rng), lo.z + size.z * u(rng)};
  for (const PointPair& p : cross_pairs_within(points, random, opt.r_max))
    rr[std::min(nb - 1, static_cast<std::size_t>(p.distance / dr))] += 1.0;

  PairCorrelation g;
  g.random_points = n_random;
  const double rho = n / volume;
  for (std::size_t b = 0; b < nb; ++b) {
    const double r0 = b * dr, r1 = r0 + dr;
    g.r.push_back(r0 + 0.5 * dr);
    g.pairs.push_back(dd[b]);
    const double shell = 4.0 / 3.0 * std::numbers::pi * (r1 * r1 * r1 - r0 * r0 * r0);
    g.g_uncorrected.push_back(2.0 * dd[b] / (n * rho * shell));
    if (rr[b] > 0.0) {
      const double v = 2.0 * dd[b] * static_cast<double>(n_random) / (rr[b] * (n - 1.0));
      g.g.push_back(v);
      // Relative variance of a ratio of independent Poisson counts; at dd = 0 use one count.
      g.g_error.push_back((dd[b] > 0.0 ? v : 2.0 * n_random / (rr[b] * (n - 1.0))) *
                          std::sqrt(1.0 / std::max(dd[b], 1.0) + 1.0 / rr[b]));
    } else {
      g.g.push_back(0.0);
      g.g_error.push_back(0.0);
    }
  }
  return g;
}

}  // namespace granbeam::analysis
