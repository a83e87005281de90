#include "sim/core/particles.hpp"

#include <algorithm>
#include <limits>
#include <numbers>
#include <numeric>

namespace granbeam {

void ParticleArrays::add(const Vec3& x, const Vec3& v, const Vec3& w, double r, double density,
                         int mat) {
  position.push_back(x);
  velocity.push_back(v);
  angular_velocity.push_back(w);
  force.push_back({});
  torque.push_back({});
  radius.push_back(0.0);
  mass.push_back(0.0);
  inv_mass.push_back(0.0);
  inv_inertia.push_back(0.0);
  id.push_back(static_cast<std::uint32_t>(id.size()));
  material.push_back(mat);
  set_radius(size() - 1, r, density);
}

void ParticleArrays::set_radius(std::size_t i, double r, double density) {
  radius[i] = r;
  ++radius_version;
  mass[i] = density * (4.0 / 3.0) * std::numbers::pi * r * r * r;
  inv_mass[i] = 1.0 / mass[i];
  inv_inertia[i] = 1.0 / (0.4 * mass[i] * r * r);
}

namespace {

// Spreads the low 21 bits of x so that two zero bits separate each pair of bits.
std::uint64_t spread3(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

template <class T>
void permute(std::vector<T>& v, std::size_t first, const std::vector<std::size_t>& order) {
  std::vector<T> tmp(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = v[first + order[k]];
  std::copy(tmp.begin(), tmp.end(), v.begin() + static_cast<std::ptrdiff_t>(first));
}

}  // namespace

void ParticleArrays::sort_spatially(std::size_t first) {
  const std::size_t n = size() - first;
  if (n < 2) return;
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
          std::numeric_limits<double>::max()};
  Vec3 hi = -lo;
  for (std::size_t i = first; i < size(); ++i) {
    const Vec3& x = position[i];
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
  }
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-300});
  const double scale = static_cast<double>((1u << 21) - 1) / extent;
  std::vector<std::uint64_t> code(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 u = (position[first + k] - lo) * scale;
    code[k] = spread3(static_cast<std::uint64_t>(u.x)) |
              spread3(static_cast<std::uint64_t>(u.y)) << 1 |
              spread3(static_cast<std::uint64_t>(u.z)) << 2;
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return code[a] < code[b]; });
  permute(position, first, order);
  permute(velocity, first, order);
  permute(angular_velocity, first, order);
  permute(force, first, order);
  permute(torque, first, order);
  permute(radius, first, order);
  permute(mass, first, order);
  permute(inv_mass, first, order);
  permute(inv_inertia, first, order);
  permute(material, first, order);
  for (std::size_t i = first; i < size(); ++i) id[i] = static_cast<std::uint32_t>(i);
}

}  // namespace granbeam
