#include "analysis/voronoi.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <voro++/voro++.hh>

#include "analysis/pairs.hpp"
#include "sim/core/error.hpp"
#include "sim/membrane/membrane_geometry.hpp"

namespace granbeam::analysis {

namespace {

// voro++ marks faces on the container walls with ids -1..-6; the membrane's faces get this one.
constexpr int kMembraneWallId = -7;

// A voro++ wall that bounds each cell by local supporting planes of the membrane. Every triangle
// carries the plane with the membrane's smoothed normal there (the area-weighted normal of the
// triangles whose centroids lie within `window` of its centroid) through the outermost membrane
// vertex within 2 `window` along that normal (twice: so that where the normal mixes two faces of
// a box the edge between them is among the vertices). Such a plane has the local membrane on its
// inner side: on a face it touches the skin's crests over the outer grains and bridges the valleys
// between them (a triangle's own plane, extended, would cut into the packing there); at an edge
// of the beam it is a chamfer through the edge; on scales above `window` it follows the beam's
// curvature. A cell is cut by the planes of the triangles within `reach` of its centre.
class MembraneWall final : public voro::wall {
 public:
  MembraneWall(const std::vector<Vec3>& vertex,
               const std::vector<std::array<std::uint32_t, 3>>& triangle, double reach,
               double window)
      : reach_(std::max(reach, 2.0 * window)) {
    lo_ = hi_ = vertex.at(0);
    for (const Vec3& v : vertex) {
      lo_ = {std::min(lo_.x, v.x), std::min(lo_.y, v.y), std::min(lo_.z, v.z)};
      hi_ = {std::max(hi_.x, v.x), std::max(hi_.y, v.y), std::max(hi_.z, v.z)};
    }
    for (int k = 0; k < 3; ++k) dims_[k] = std::max(1, int(std::ceil(axis(hi_ - lo_, k) / reach_)));
    grid_.resize(std::size_t(dims_[0]) * dims_[1] * dims_[2]);
    std::vector<std::vector<std::size_t>> vgrid(grid_.size()), cgrid(grid_.size());
    std::vector<Vec3> area, centroid;
    for (const auto& t : triangle) {
      Tri tr{vertex.at(t[0]), vertex.at(t[1]), vertex.at(t[2]), {}, 0.0};
      const Vec3 a = area_vector(tr.a, tr.b, tr.c);
      if (!(norm(a) > 0.0)) continue;  // degenerate triangle: no plane
      const std::size_t id = tris_.size();
      tris_.push_back(tr);
      area.push_back(a);
      centroid.push_back((tr.a + tr.b + tr.c) * (1.0 / 3.0));
      cgrid[cell_index(centroid.back())].push_back(id);
      // Register the triangle in every grid cell its bounding box touches.
      int c0[3], c1[3];
      for (int k = 0; k < 3; ++k) {
        const double lo = std::min({axis(tr.a, k), axis(tr.b, k), axis(tr.c, k)});
        const double hi = std::max({axis(tr.a, k), axis(tr.b, k), axis(tr.c, k)});
        c0[k] = cell_of(lo, k), c1[k] = cell_of(hi, k);
      }
      for (int i = c0[0]; i <= c1[0]; ++i)
        for (int j = c0[1]; j <= c1[1]; ++j)
          for (int l = c0[2]; l <= c1[2]; ++l) grid_[index(i, j, l)].push_back(id);
    }
    for (std::size_t v = 0; v < vertex.size(); ++v) vgrid[cell_index(vertex[v])].push_back(v);
    for (std::size_t t = 0; t < tris_.size(); ++t) {
      const Vec3& c = centroid[t];
      Vec3 n{};
      neighbourhood(c, [&](std::size_t cell) {
        for (std::size_t u : cgrid[cell])
          if (norm(centroid[u] - c) < window) n += area[u];
      });
      const double len = norm(n);
      n = len > 0.0 ? n * (1.0 / len) : area[t] * (1.0 / norm(area[t]));
      double offset = std::max({dot(n, tris_[t].a), dot(n, tris_[t].b), dot(n, tris_[t].c)});
      neighbourhood(c, [&](std::size_t cell) {
        for (std::size_t v : vgrid[cell])
          if (norm(vertex[v] - c) < 2.0 * window) offset = std::max(offset, dot(n, vertex[v]));
      });
      tris_[t].n = n, tris_[t].offset = offset;
    }
    mark_.assign(tris_.size(), 0);
  }
  const Vec3& lo() const { return lo_; }
  const Vec3& hi() const { return hi_; }

  bool point_inside(double, double, double) override { return true; }
  bool cut_cell(voro::voronoicell& c, double x, double y, double z) override {
    return cut(c, x, y, z);
  }
  bool cut_cell(voro::voronoicell_neighbor& c, double x, double y, double z) override {
    return cut(c, x, y, z);
  }

 private:
  struct Tri {
    Vec3 a, b, c;   // vertices
    Vec3 n;         // outward unit normal of its supporting plane n . r = offset
    double offset;  // m
  };
  static double axis(const Vec3& v, int k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }
  int cell_of(double v, int k) const {
    const int c = static_cast<int>(std::floor((v - axis(lo_, k)) / reach_));
    return std::clamp(c, 0, dims_[k] - 1);
  }
  std::size_t index(int i, int j, int l) const {
    return (std::size_t(l) * dims_[1] + j) * dims_[0] + i;
  }
  std::size_t cell_index(const Vec3& p) const {
    return index(cell_of(p.x, 0), cell_of(p.y, 1), cell_of(p.z, 2));
  }
  // Calls f(grid cell) for the 27 grid cells around p (fewer at the grid's edges).
  template <class F>
  void neighbourhood(const Vec3& p, F&& f) const {
    const int ci = cell_of(p.x, 0), cj = cell_of(p.y, 1), cl = cell_of(p.z, 2);
    for (int i = std::max(0, ci - 1); i <= std::min(dims_[0] - 1, ci + 1); ++i)
      for (int j = std::max(0, cj - 1); j <= std::min(dims_[1] - 1, cj + 1); ++j)
        for (int l = std::max(0, cl - 1); l <= std::min(dims_[2] - 1, cl + 1); ++l)
          f(index(i, j, l));
  }

  template <class Cell>
  bool cut(Cell& cell, double x, double y, double z) {
    const Vec3 p{x, y, z};
    ++stamp_;
    used_.clear();
    bool ok = true;
    neighbourhood(p, [&](std::size_t g) {
      for (std::size_t t : grid_[g]) {
        if (!ok || mark_[t] == stamp_) continue;
        mark_[t] = stamp_;
        const Tri& tr = tris_[t];
        if (norm(closest_point_on_triangle(p, tr.a, tr.b, tr.c).point - p) >= reach_) continue;
        const double dist = tr.offset - dot(tr.n, p);  // > 0: the centre is inside the plane
        if (!(dist > 0.0)) continue;
        // Equal planes (a flat face) cut once.
        bool seen = false;
        for (const auto& [n, d] : used_)
          if (norm(n - tr.n) < 1e-12 && std::abs(d - dist) < 1e-12 * reach_) {
            seen = true;
            break;
          }
        if (seen) continue;
        used_.push_back({tr.n, dist});
        // voro++'s plane r . n = dist relative to the centre: nplane(n, 2 dist).
        if (!cell.nplane(tr.n.x, tr.n.y, tr.n.z, 2.0 * dist, kMembraneWallId)) ok = false;
      }
    });
    return ok;
  }

  double reach_;
  Vec3 lo_, hi_;
  int dims_[3] = {1, 1, 1};
  std::vector<Tri> tris_;
  std::vector<std::vector<std::size_t>> grid_;
  std::vector<unsigned> mark_;
  unsigned stamp_ = 0;
  std::vector<std::pair<Vec3, double>> used_;
};

// Cells of every particle in `con`, volumes, phi and the boundary flags.
VoronoiVolumes compute_cells(voro::container_poly& con, const std::vector<double>& radius) {
  const std::size_t n = radius.size();
  VoronoiVolumes v;
  v.cell_volume.assign(n, 0.0);
  v.volume_fraction.assign(n, 0.0);
  v.on_boundary.assign(n, 0);
  std::vector<std::uint8_t> done(n, 0);
  voro::c_loop_all loop(con);
  voro::voronoicell_neighbor cell;
  std::vector<int> neighbours;
  if (loop.start()) do {
      if (!con.compute_cell(cell, loop)) continue;
      const auto id = static_cast<std::size_t>(loop.pid());
      v.cell_volume[id] = cell.volume();
      cell.neighbors(neighbours);
      // voro++ labels faces on the container walls (and on added walls) with negative ids.
      v.on_boundary[id] =
          std::any_of(neighbours.begin(), neighbours.end(), [](int k) { return k < 0; });
      if (std::any_of(neighbours.begin(), neighbours.end(), [](int k) { return k < 0 && k >= -6; }))
        ++v.box_cells;
      done[id] = 1;
    } while (loop.inc());
  for (std::size_t i = 0; i < n; ++i) {
    if (!done[i]) throw std::invalid_argument("voronoi: no cell for particle " + std::to_string(i));
    v.total_volume += v.cell_volume[i];
    v.volume_fraction[i] = 4.0 / 3.0 * std::numbers::pi * std::pow(radius[i], 3) / v.cell_volume[i];
    v.boundary_cells += v.on_boundary[i];
  }
  return v;
}

void check_inside(const std::vector<Vec3>& position, const Vec3& lo, const Vec3& hi) {
  for (std::size_t i = 0; i < position.size(); ++i) {
    const Vec3& p = position[i];
    if (p.x < lo.x || p.x > hi.x || p.y < lo.y || p.y > hi.y || p.z < lo.z || p.z > hi.z)
      throw std::invalid_argument("voronoi: particle " + std::to_string(i) +
                                  " lies outside the container");
  }
}

// About 5 particles per voro++ block, blocks roughly cubic.
int blocks(double length, const Vec3& size, std::size_t n) {
  const double block = std::cbrt(size.x * size.y * size.z * 5.0 / std::max<double>(1.0, n));
  return std::max(1, static_cast<int>(std::ceil(length / block)));
}

}  // namespace

VoronoiVolumes radical_voronoi(const std::vector<Vec3>& position, const std::vector<double>& radius,
                               const Vec3& lo, const Vec3& hi) {
  const std::size_t n = position.size();
  if (radius.size() != n) throw std::invalid_argument("voronoi: positions and radii differ");
  const Vec3 size = hi - lo;
  if (!(size.x > 0.0 && size.y > 0.0 && size.z > 0.0))
    throw std::invalid_argument("voronoi: empty container");
  check_inside(position, lo, hi);
  voro::container_poly con(lo.x, hi.x, lo.y, hi.y, lo.z, hi.z, blocks(size.x, size, n),
                           blocks(size.y, size, n), blocks(size.z, size, n), false, false, false,
                           8);
  for (std::size_t i = 0; i < n; ++i)
    con.put(static_cast<int>(i), position[i].x, position[i].y, position[i].z, radius[i]);
  VoronoiVolumes v = compute_cells(con, radius);
  v.container_volume = size.x * size.y * size.z;
  return v;
}

VoronoiVolumes radical_voronoi_in_membrane(
    const std::vector<Vec3>& position, const std::vector<double>& radius,
    const std::vector<Vec3>& vertex, const std::vector<std::array<std::uint32_t, 3>>& triangle,
    double reach, double window) {
  const std::size_t n = position.size();
  if (radius.size() != n) throw std::invalid_argument("voronoi: positions and radii differ");
  if (vertex.size() < 4 || triangle.size() < 4)
    throw std::invalid_argument("voronoi: the membrane has fewer than 4 vertices or triangles");
  if (!(reach > 0.0)) throw std::invalid_argument("voronoi: the membrane reach must be positive");
  MembraneWall wall(vertex, triangle, reach, window);
  const Vec3 lo = wall.lo(), hi = wall.hi(), size = hi - lo;
  if (!(size.x > 0.0 && size.y > 0.0 && size.z > 0.0))
    throw std::invalid_argument("voronoi: flat membrane");
  check_inside(position, lo, hi);
  voro::container_poly con(lo.x, hi.x, lo.y, hi.y, lo.z, hi.z, blocks(size.x, size, n),
                           blocks(size.y, size, n), blocks(size.z, size, n), false, false, false,
                           8);
  con.add_wall(wall);
  for (std::size_t i = 0; i < n; ++i)
    con.put(static_cast<int>(i), position[i].x, position[i].y, position[i].z, radius[i]);
  VoronoiVolumes v = compute_cells(con, radius);
  std::vector<std::uint32_t> flat;
  flat.reserve(3 * triangle.size());
  for (const auto& t : triangle) flat.insert(flat.end(), t.begin(), t.end());
  v.container_volume = enclosed_volume(vertex, flat);
  return v;
}

VoronoiVolumes frame_voronoi(const GranbeamFile& f, long frame, std::string& container) {
  const auto x = f.positions(frame);
  const auto r = f.radii(frame);
  std::vector<Vec3> mv;
  std::vector<std::array<std::uint32_t, 3>> mt;
  try {
    if (f.membrane_frame(frame, mv, mt)) {
      const double reach = 1.5 * mean_diameter(r);
      container = fmt::format(
          "the membrane of the frame: each cell cut by the membrane's local supporting planes "
          "(smoothed normal and outermost vertex within {:.6g} m = 1.5 d_mean) of the triangles "
          "within that distance of its centre",
          reach);
      return radical_voronoi_in_membrane(x, r, mv, mt, reach, reach);
    }
    Vec3 lo, hi;
    bounding_box(x, lo, hi);
    const double rmax = *std::max_element(r.begin(), r.end());
    lo -= Vec3{rmax, rmax, rmax}, hi += Vec3{rmax, rmax, rmax};
    container = "no membrane frames: bounding box of the centres grown by the largest radius";
    return radical_voronoi(x, r, lo, hi);
  } catch (const std::invalid_argument& e) {
    throw InputError(f.path() + ": " + e.what());
  }
}

}  // namespace granbeam::analysis
