#include "analysis/coarse_grain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "analysis/pairs.hpp"

namespace granbeam::analysis {

CoarseField coarse_grain(const std::vector<Vec3>& position, const std::vector<Vec3>& value,
                         const std::vector<double>& weight, const std::vector<Vec3>& query,
                         double width) {
  if (value.size() != position.size() || (!weight.empty() && weight.size() != position.size()))
    throw std::invalid_argument("coarse graining: positions, values and weights differ in count");
  if (!(width > 0.0)) throw std::invalid_argument("coarse graining: kernel width must be positive");
  const double cut = 3.0 * width;
  // Mass of a 3D standard Gaussian inside radius c: erf(c/sqrt2) - sqrt(2/pi) c exp(-c^2/2).
  const double inside = std::erf(3.0 / std::numbers::sqrt2) -
                        std::sqrt(2.0 / std::numbers::pi) * 3.0 * std::exp(-4.5);
  const double z = std::pow(2.0 * std::numbers::pi * width * width, 1.5) * inside;
  CoarseField f;
  f.value.assign(query.size(), Vec3{});
  f.density.assign(query.size(), 0.0);
  std::vector<Vec3> sum(query.size());
  for (const PointPair& p : cross_pairs_within(query, position, cut)) {
    const double w = (weight.empty() ? 1.0 : weight[p.j]) *
                     std::exp(-0.5 * p.distance * p.distance / (width * width)) / z;
    sum[p.i] += w * value[p.j];
    f.density[p.i] += w;
  }
  for (std::size_t q = 0; q < query.size(); ++q)
    if (f.density[q] > 0.0) f.value[q] = sum[q] * (1.0 / f.density[q]);
  return f;
}

std::vector<Vec3> centre_relative_displacement(const std::vector<Vec3>& before,
                                               const std::vector<Vec3>& after, const Vec3& centre,
                                               const Vec3& centre_motion) {
  if (before.size() != after.size())
    throw std::invalid_argument("displacement: snapshots differ in particle count");
  std::vector<Vec3> d(after.size());
  for (std::size_t i = 0; i < after.size(); ++i) {
    const Vec3 u = after[i] - before[i] - centre_motion, rel = after[i] - centre - centre_motion;
    const double len = norm(rel);
    const Vec3 e = len > 0.0 ? rel * (1.0 / len) : Vec3{};
    d[i] = {u.x * e.x, u.y * e.y, u.z * e.z};
  }
  return d;
}

Vec3 beam_motion_at(const std::vector<Vec3>& before, const std::vector<Vec3>& after,
                    const Vec3& point, double width) {
  if (before.size() != after.size())
    throw std::invalid_argument("displacement: snapshots differ in particle count");
  std::vector<Vec3> u(before.size());
  for (std::size_t i = 0; i < before.size(); ++i) u[i] = after[i] - before[i];
  const CoarseField f = coarse_grain(before, u, {}, {point}, width);
  if (!(f.density[0] > 0.0))
    throw std::invalid_argument("displacement: no grain within 3 kernel widths of the centre");
  return f.value[0];
}

Vec3 beam_midspan_centre(const std::vector<Vec3>& position, double length, double width) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec3& p : position)
    if (std::abs(p.x - 0.5 * length) <= width) lo = std::min(lo, p.z), hi = std::max(hi, p.z);
  if (!(lo <= hi)) throw std::invalid_argument("displacement: no grain within d_mean of x = L/2");
  return {0.5 * length, 0.0, 0.5 * (lo + hi)};
}

NeutralPlane neutral_plane(const std::vector<double>& xi, const std::vector<double>& value,
                           const std::vector<std::uint8_t>& use, int bins) {
  if (bins < 1) throw std::invalid_argument("neutral plane: bins must be positive");
  if (xi.size() != value.size() || use.size() != value.size())
    throw std::invalid_argument("neutral plane: heights, values and flags differ in count");
  NeutralPlane n;
  const auto nb = static_cast<std::size_t>(bins);
  std::vector<double> sum(nb, 0.0);
  n.count.assign(nb, 0.0);
  for (std::size_t i = 0; i < xi.size(); ++i) {
    if (!use[i] || !std::isfinite(value[i]) || !std::isfinite(xi[i])) continue;
    const long b = std::clamp(static_cast<long>(std::floor((xi[i] + 1.0) * 0.5 * bins)), 0L,
                              static_cast<long>(bins) - 1);
    sum[static_cast<std::size_t>(b)] += value[i], n.count[static_cast<std::size_t>(b)] += 1.0;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t b = 0; b < nb; ++b) {
    n.xi_centre.push_back(-1.0 + (static_cast<double>(b) + 0.5) * 2.0 / bins);
    n.mean_value.push_back(n.count[b] > 0.0 ? sum[b] / n.count[b] : nan);
  }
  n.xi = nan;
  long above = -1;  // the last non-empty bin seen, scanning down from the top
  for (long b = static_cast<long>(nb) - 1; b >= 0; --b) {
    const auto k = static_cast<std::size_t>(b);
    if (!(n.count[k] > 0.0)) continue;
    if (above >= 0) {
      const auto a = static_cast<std::size_t>(above);
      const double va = n.mean_value[a], vb = n.mean_value[k];
      if ((va < 0.0) != (vb < 0.0)) {
        ++n.crossings;
        if (std::isnan(n.xi) && va < 0.0) {
          const double t = va / (va - vb);  // va < 0 <= vb
          n.xi = n.xi_centre[a] + t * (n.xi_centre[k] - n.xi_centre[a]);
        }
      }
    }
    above = b;
  }
  return n;
}

}  // namespace granbeam::analysis
