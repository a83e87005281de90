#include "analysis/voronoi.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <voro++/voro++.hh>

namespace granbeam::analysis {

VoronoiVolumes radical_voronoi(const std::vector<Vec3>& position, const std::vector<double>& radius,
                               const Vec3& lo, const Vec3& hi) {
  const std::size_t n = position.size();
  if (radius.size() != n) throw std::invalid_argument("voronoi: positions and radii differ");
  const Vec3 size = hi - lo;
  if (!(size.x > 0.0 && size.y > 0.0 && size.z > 0.0))
    throw std::invalid_argument("voronoi: empty container");
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = position[i];
    if (p.x < lo.x || p.x > hi.x || p.y < lo.y || p.y > hi.y || p.z < lo.z || p.z > hi.z)
      throw std::invalid_argument("voronoi: particle " + std::to_string(i) +
                                  " lies outside the container");
  }
  // About 5 particles per voro++ block, blocks roughly cubic.
  const double block = std::cbrt(size.x * size.y * size.z * 5.0 / std::max<double>(1.0, n));
  auto blocks = [&](double l) { return std::max(1, static_cast<int>(std::ceil(l / block))); };
  voro::container_poly con(lo.x, hi.x, lo.y, hi.y, lo.z, hi.z, blocks(size.x), blocks(size.y),
                           blocks(size.z), false, false, false, 8);
  for (std::size_t i = 0; i < n; ++i)
    con.put(static_cast<int>(i), position[i].x, position[i].y, position[i].z, radius[i]);

  VoronoiVolumes v;
  v.cell_volume.assign(n, 0.0);
  v.volume_fraction.assign(n, 0.0);
  v.on_boundary.assign(n, 0);
  v.container_volume = size.x * size.y * size.z;
  std::vector<std::uint8_t> done(n, 0);
  voro::c_loop_all loop(con);
  voro::voronoicell_neighbor cell;
  std::vector<int> neighbours;
  if (loop.start()) do {
      if (!con.compute_cell(cell, loop)) continue;
      const auto id = static_cast<std::size_t>(loop.pid());
      v.cell_volume[id] = cell.volume();
      cell.neighbors(neighbours);
      // voro++ labels faces on the container walls with negative ids.
      v.on_boundary[id] =
          std::any_of(neighbours.begin(), neighbours.end(), [](int k) { return k < 0; });
      done[id] = 1;
    } while (loop.inc());
  for (std::size_t i = 0; i < n; ++i) {
    if (!done[i]) throw std::invalid_argument("voronoi: no cell for particle " + std::to_string(i));
    v.total_volume += v.cell_volume[i];
    v.volume_fraction[i] = 4.0 / 3.0 * std::numbers::pi * std::pow(radius[i], 3) / v.cell_volume[i];
  }
  return v;
}

}  // namespace granbeam::analysis
