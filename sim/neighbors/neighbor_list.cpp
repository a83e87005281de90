#include "sim/neighbors/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granbeam {

namespace {

// Uniform grid over the particles' bounding box; cell edge >= the largest pair cutoff.
struct CellGrid {
  Vec3 origin;
  double inv_cell = 0.0;
  int nx = 1, ny = 1, nz = 1;
  std::vector<std::uint32_t> cell_start;  // CSR over cells
  std::vector<std::uint32_t> members;     // particle slots sorted by cell, ascending within a cell

  int clamp_axis(double v, int n) const {
    const int c = static_cast<int>(std::floor(v * inv_cell));
    return std::clamp(c, 0, n - 1);
  }
  int cell_of(const Vec3& x, int& cx, int& cy, int& cz) const {
    cx = clamp_axis(x.x - origin.x, nx);
    cy = clamp_axis(x.y - origin.y, ny);
    cz = clamp_axis(x.z - origin.z, nz);
    return (cz * ny + cy) * nx + cx;
  }

  void build(const ParticleArrays& p, double cell) {
    const std::size_t n = p.size();
    Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
            std::numeric_limits<double>::max()};
    Vec3 hi = -lo;
    for (const Vec3& x : p.position) {
      lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
      hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
    }
    origin = lo;
    // Cap the cell count near 2 N so a dilute or escaping particle cannot blow up memory.
    const double max_cells = std::max<double>(27.0, 2.0 * static_cast<double>(n));
    auto count = [](double extent, double c) {
      return std::max(1, static_cast<int>(std::ceil(extent / c)));
    };
    for (;;) {
      nx = count(hi.x - lo.x, cell), ny = count(hi.y - lo.y, cell), nz = count(hi.z - lo.z, cell);
      if (static_cast<double>(nx) * ny * nz <= max_cells) break;
      cell *= 1.26;
    }
    inv_cell = 1.0 / cell;
    const std::size_t ncell = static_cast<std::size_t>(nx) * ny * nz;
    cell_start.assign(ncell + 1, 0);
    std::vector<std::uint32_t> cell_index(n);
    int cx, cy, cz;
    for (std::size_t i = 0; i < n; ++i) {
      cell_index[i] = static_cast<std::uint32_t>(cell_of(p.position[i], cx, cy, cz));
      ++cell_start[cell_index[i] + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) cell_start[c + 1] += cell_start[c];
    members.resize(n);
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      members[fill[cell_index[i]]++] = static_cast<std::uint32_t>(i);
  }
};

}  // namespace

void NeighborList::build(const ParticleArrays& p) {
  const std::size_t n = p.size();
  double r_max = 0.0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  CellGrid grid;
  grid.build(p, 2.0 * r_max + skin_);

  // Two passes over owners (count, then fill), each owner independent: deterministic in parallel.
  offset_.assign(n + 1, 0);
  auto visit = [&](std::size_t i, auto&& emit) {
    const Vec3 xi = p.position[i];
    const double ri = p.radius[i];
    int cx, cy, cz;
    grid.cell_of(xi, cx, cy, cz);
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = cz + dz;
      if (z < 0 || z >= grid.nz) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = cy + dy;
        if (y < 0 || y >= grid.ny) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx;
          if (x < 0 || x >= grid.nx) continue;
          const int c = (z * grid.ny + y) * grid.nx + x;
          for (std::uint32_t m = grid.cell_start[c]; m < grid.cell_start[c + 1]; ++m) {
            const std::uint32_t j = grid.members[m];
            if (j <= i) continue;
            const double cut = ri + p.radius[j] + skin_;
            if (norm2(xi - p.position[j]) < cut * cut) emit(j);
          }
        }
      }
    }
  };
  const long long nn = static_cast<long long>(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (long long i = 0; i < nn; ++i) {
    std::uint32_t count = 0;
    visit(static_cast<std::size_t>(i), [&](std::uint32_t) { ++count; });
    offset_[i + 1] = count;
  }
  for (std::size_t i = 0; i < n; ++i) offset_[i + 1] += offset_[i];
  const std::size_t npairs = offset_[n];
  partner_.resize(npairs);
  owner_.resize(npairs);
#pragma omp parallel for schedule(dynamic, 256)
  for (long long i = 0; i < nn; ++i) {
    std::uint32_t k = offset_[i];
    visit(static_cast<std::size_t>(i), [&](std::uint32_t j) {
      owner_[k] = static_cast<std::uint32_t>(i);
      partner_[k++] = j;
    });
    std::sort(partner_.begin() + offset_[i], partner_.begin() + offset_[i + 1]);
  }

  // Reverse index for the ordered gather: pairs where j is the partner, ascending pair index.
  rev_offset_.assign(n + 1, 0);
  for (std::uint32_t j : partner_) ++rev_offset_[j + 1];
  for (std::size_t i = 0; i < n; ++i) rev_offset_[i + 1] += rev_offset_[i];
  rev_pair_.resize(npairs);
  std::vector<std::uint32_t> fill(rev_offset_.begin(), rev_offset_.end() - 1);
  for (std::size_t k = 0; k < npairs; ++k)
    rev_pair_[fill[partner_[k]]++] = static_cast<std::uint32_t>(k);

  position_at_build_ = p.position;
  radius_at_build_ = p.radius;
  ++builds_;
}

void NeighborList::build_reference_only(const ParticleArrays& p) {
  position_at_build_ = p.position;
  radius_at_build_ = p.radius;
  ++builds_;
}

double max_motion_since(const ParticleArrays& p, const std::vector<Vec3>& position_ref,
                        const std::vector<double>& radius_ref) {
  if (position_ref.size() != p.size() || radius_ref.size() != p.size())
    return std::numeric_limits<double>::infinity();
  // A maximum does not depend on the order it is taken in: the threads' partial maxima give the
  // serial loop's value exactly (std::max ignores a NaN second argument, in either form).
  double d2max = 0.0, grow_max = 0.0;
  const long long n = static_cast<long long>(p.size());
#pragma omp parallel for schedule(static) reduction(max : d2max, grow_max)
  for (long long i = 0; i < n; ++i) {
    d2max = std::max(d2max, norm2(p.position[i] - position_ref[i]));
    grow_max = std::max(grow_max, p.radius[i] - radius_ref[i]);
  }
  return std::sqrt(d2max) + grow_max;
}

double max_displacement_since(const std::vector<Vec3>& position,
                              const std::vector<Vec3>& position_ref) {
  if (position_ref.size() != position.size()) return std::numeric_limits<double>::infinity();
  double d2max = 0.0;
  const long long n = static_cast<long long>(position.size());
#pragma omp parallel for schedule(static) reduction(max : d2max)
  for (long long i = 0; i < n; ++i) d2max = std::max(d2max, norm2(position[i] - position_ref[i]));
  return std::sqrt(d2max);
}

double NeighborList::max_motion_since_build(const ParticleArrays& p) const {
  return max_motion_since(p, position_at_build_, radius_at_build_);
}

bool NeighborList::needs_rebuild(const ParticleArrays& p, double max_wall_travel) const {
  return needs_rebuild_for(max_motion_since_build(p), max_wall_travel);
}

}  // namespace granbeam
