#include "analysis/pairs.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granbeam::analysis {

namespace {

// Cells of edge >= cutoff over the bounding box of `points`; cell c holds the indices in
// start[c]..start[c+1] of `order`.
struct CellGrid {
  Vec3 lo;
  double edge = 1.0;
  long nx = 1, ny = 1, nz = 1;
  std::vector<std::size_t> start, order;

  long clamp_index(double v, double origin, long n) const {
    const long k = static_cast<long>(std::floor((v - origin) / edge));
    return std::clamp(k, 0L, n - 1);
  }
  long cell_of(const Vec3& p, long& ix, long& iy, long& iz) const {
    ix = clamp_index(p.x, lo.x, nx);
    iy = clamp_index(p.y, lo.y, ny);
    iz = clamp_index(p.z, lo.z, nz);
    return (iz * ny + iy) * nx + ix;
  }

  CellGrid(const std::vector<Vec3>& points, double cutoff) {
    if (!(cutoff > 0.0)) throw std::invalid_argument("pair cutoff must be positive");
    Vec3 hi = points.empty() ? Vec3{} : points[0];
    lo = hi;
    for (const Vec3& p : points) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    // Cap the cell count (a tiny cutoff in a big domain) at about 8 cells per point.
    const double max_cells = 8.0 * static_cast<double>(points.size()) + 8.0;
    edge = cutoff;
    auto count = [&](double e) {
      return std::floor((hi.x - lo.x) / e + 1) * std::floor((hi.y - lo.y) / e + 1) *
             std::floor((hi.z - lo.z) / e + 1);
    };
    while (count(edge) > max_cells) edge *= 1.5;
    nx = static_cast<long>((hi.x - lo.x) / edge) + 1;
    ny = static_cast<long>((hi.y - lo.y) / edge) + 1;
    nz = static_cast<long>((hi.z - lo.z) / edge) + 1;
    std::vector<long> cell(points.size());
    start.assign(static_cast<std::size_t>(nx * ny * nz) + 1, 0);
    long ix, iy, iz;
    for (std::size_t k = 0; k < points.size(); ++k) {
      cell[k] = cell_of(points[k], ix, iy, iz);
      ++start[static_cast<std::size_t>(cell[k]) + 1];
    }
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    order.resize(points.size());
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < points.size(); ++k)
      order[fill[static_cast<std::size_t>(cell[k])]++] = k;
  }

  // Calls f(k) for every point k of the grid in the 27 cells around the cell of p.
  template <class F>
  void for_each_near(const Vec3& p, F&& f) const {
    long ix, iy, iz;
    cell_of(p, ix, iy, iz);
    for (long z = std::max(0L, iz - 1); z <= std::min(nz - 1, iz + 1); ++z)
      for (long y = std::max(0L, iy - 1); y <= std::min(ny - 1, iy + 1); ++y)
        for (long x = std::max(0L, ix - 1); x <= std::min(nx - 1, ix + 1); ++x) {
          const auto c = static_cast<std::size_t>((z * ny + y) * nx + x);
          for (std::size_t s = start[c]; s < start[c + 1]; ++s) f(order[s]);
        }
  }
};

}  // namespace

std::vector<PointPair> pairs_within(const std::vector<Vec3>& points, double cutoff) {
  const CellGrid grid(points, cutoff);
  std::vector<PointPair> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    grid.for_each_near(points[i], [&](std::size_t j) {
      if (j <= i) return;
      const double d = norm(points[i] - points[j]);
      if (d < cutoff)
        out.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), d});
    });
  }
  std::sort(out.begin(), out.end(), [](const PointPair& a, const PointPair& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  return out;
}

std::vector<PointPair> cross_pairs_within(const std::vector<Vec3>& a, const std::vector<Vec3>& b,
                                          double cutoff) {
  std::vector<PointPair> out;
  if (a.empty() || b.empty()) return out;
  const CellGrid grid(b, cutoff);
  for (std::size_t i = 0; i < a.size(); ++i) {
    // Points of `a` outside b's box are clamped into the border cells; the distance test decides.
    grid.for_each_near(a[i], [&](std::size_t j) {
      const double d = norm(a[i] - b[j]);
      if (d < cutoff)
        out.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), d});
    });
  }
  return out;
}

double mean_diameter(const std::vector<double>& radius) {
  if (radius.empty()) throw std::invalid_argument("mean diameter of no particles");
  double s = 0.0;
  for (double r : radius) s += 2.0 * r;
  return s / static_cast<double>(radius.size());
}

void bounding_box(const std::vector<Vec3>& points, Vec3& lo, Vec3& hi) {
  lo = hi = points.at(0);
  for (const Vec3& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
}

}  // namespace granbeam::analysis
