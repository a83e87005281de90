#include "sim/core/placement.hpp"

#include <cmath>
#include <numbers>
#include <unordered_map>

#include <fmt/format.h>

#include "sim/core/error.hpp"
#include "sim/core/interrupt.hpp"

namespace granbeam {

namespace {

// Sparse hash grid of placed spheres for overlap queries during placement.
struct HashGrid {
  double cell;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
  static std::uint64_t key(long long x, long long y, long long z) {
    return (static_cast<std::uint64_t>(x & 0x1fffff) << 42) |
           (static_cast<std::uint64_t>(y & 0x1fffff) << 21) |
           static_cast<std::uint64_t>(z & 0x1fffff);
  }
  long long c(double v) const { return static_cast<long long>(std::floor(v / cell)); }
  void insert(const Vec3& x, std::uint32_t i) { cells[key(c(x.x), c(x.y), c(x.z))].push_back(i); }
  bool overlaps(const ParticleArrays& p, const Vec3& x, double r) const {
    const long long cx = c(x.x), cy = c(x.y), cz = c(x.z);
    for (long long dz = -1; dz <= 1; ++dz)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dx = -1; dx <= 1; ++dx) {
          auto it = cells.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells.end()) continue;
          for (std::uint32_t j : it->second) {
            const double s = r + p.radius[j];
            if (norm2(x - p.position[j]) < s * s) return true;
          }
        }
    return false;
  }
};

}  // namespace

void place_random(ParticleArrays& p, const RandomPlacement& spec, Rng& rng,
                  const std::string& where) {
  double r_all_max = spec.radius_max;
  for (double r : p.radius) r_all_max = std::max(r_all_max, r);
  HashGrid grid{2.0 * r_all_max, {}};
  for (std::size_t i = 0; i < p.size(); ++i)
    grid.insert(p.position[i], static_cast<std::uint32_t>(i));
  const Vec3 ext = spec.box_max - spec.box_min;
  if (ext.x < 2 * spec.radius_max || ext.y < 2 * spec.radius_max || ext.z < 2 * spec.radius_max)
    throw InputError(fmt::format("{}: box is smaller than one particle diameter", where));
  double placed_volume = 0.0;
  for (std::size_t n = 0; n < spec.count; ++n) {
    if (n % 1024 == 0) throw_if_interrupted("random placement");
    const double r = rng.uniform(spec.radius_min, spec.radius_max);
    bool ok = false;
    Vec3 x;
    for (std::size_t attempt = 0; attempt < spec.max_attempts && !ok; ++attempt) {
      x = {rng.uniform(spec.box_min.x + r, spec.box_max.x - r),
           rng.uniform(spec.box_min.y + r, spec.box_max.y - r),
           rng.uniform(spec.box_min.z + r, spec.box_max.z - r)};
      ok = !grid.overlaps(p, x, r);
    }
    if (!ok) {
      const double box_volume = ext.x * ext.y * ext.z;
      throw InputError(fmt::format(
          "{}: could not place particle {} of {} without overlap after {} attempts "
          "(volume fraction reached {:.3f}; random sequential placement jams near 0.38)",
          where, n + 1, spec.count, spec.max_attempts, placed_volume / box_volume));
    }
    Vec3 v = spec.velocity;
    if (spec.random_speed > 0.0) {
      // Uniform direction on the sphere.
      const double cz = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2.0 * std::numbers::pi);
      const double sz = std::sqrt(1.0 - cz * cz);
      v += Vec3{sz * std::cos(phi), sz * std::sin(phi), cz} * spec.random_speed;
    }
    p.add(x, v, {}, r, spec.density, spec.material);
    grid.insert(x, static_cast<std::uint32_t>(p.size() - 1));
    placed_volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
}

}  // namespace granbeam
