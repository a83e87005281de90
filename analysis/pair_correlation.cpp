#include "analysis/pair_correlation.hpp"

#include <algorithm>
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

PaperPairCorrelation paper_pair_correlation(const std::vector<Vec3>& points,
                                            const std::vector<double>& radius, double r_max,
                                            int bins, const std::vector<std::uint8_t>& centre) {
  const std::size_t n = points.size();
  if (!(r_max > 0.0) || bins < 1)
    throw std::invalid_argument("pair correlation: r_max and bins must be positive");
  if (n < 2) throw std::invalid_argument("pair correlation: needs 2 or more points");
  if (radius.size() != n)
    throw std::invalid_argument("pair correlation: positions and radii differ");
  if (!centre.empty() && centre.size() != n)
    throw std::invalid_argument("pair correlation: centre mask and positions differ");
  auto is_centre = [&](std::size_t i) { return centre.empty() || centre[i] != 0; };
  PaperPairCorrelation g;
  double r_sum = 0.0, r_big = 0.0;
  for (double r : radius) r_sum += r, r_big = std::max(r_big, r);
  g.r_mean = r_sum / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) g.centres += is_centre(i) ? 1 : 0;
  if (g.centres == 0) throw std::invalid_argument("pair correlation: no centre grain");
  const double dr = r_max / bins;
  const auto nb = static_cast<std::size_t>(bins);
  std::vector<double> count(nb, 0.0);
  // Sphere of radius r_b about c cuts the body (radius rj) of a grain at distance s when
  // |s - r_b| < rj: the bins b with s - rj < (b + 1/2) dr < s + rj.
  auto add = [&](double s, double rj) {
    const double lo = (s - rj) / dr - 0.5, hi = (s + rj) / dr - 0.5;
    const long b0 = std::max(0L, static_cast<long>(std::floor(lo))),
               b1 = std::min(static_cast<long>(nb) - 1, static_cast<long>(std::ceil(hi)));
    for (long b = b0; b <= b1; ++b) {
      const double rb = (static_cast<double>(b) + 0.5) * dr;
      if (std::abs(s - rb) < rj) count[static_cast<std::size_t>(b)] += 1.0;
    }
  };
  for (const PointPair& p : pairs_within(points, r_max + r_big)) {
    if (is_centre(p.i)) add(p.distance, radius[p.j]);
    if (is_centre(p.j)) add(p.distance, radius[p.i]);
  }
  const double c = static_cast<double>(g.centres);
  for (std::size_t b = 0; b < nb; ++b) {
    const double rb = (static_cast<double>(b) + 0.5) * dr, q = rb / g.r_mean;
    g.r.push_back(rb);
    g.n_mean.push_back(count[b] / c);
    g.g.push_back(count[b] / c / (4.0 * std::numbers::pi * q * q));
  }
  return g;
}

}  // namespace granbeam::analysis
