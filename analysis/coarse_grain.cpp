#include "analysis/coarse_grain.hpp"

#include <cmath>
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
                                               const std::vector<Vec3>& after, const Vec3& centre) {
  if (before.size() != after.size())
    throw std::invalid_argument("displacement: snapshots differ in particle count");
  std::vector<Vec3> d(after.size());
  for (std::size_t i = 0; i < after.size(); ++i) {
    const Vec3 u = after[i] - before[i], rel = after[i] - centre;
    const double len = norm(rel);
    const Vec3 e = len > 0.0 ? rel * (1.0 / len) : Vec3{};
    d[i] = {u.x * e.x, u.y * e.y, u.z * e.z};
  }
  return d;
}

}  // namespace granbeam::analysis
