#pragma once
// Local volume fraction from radical (power) Voronoi cells, voro++ container_poly bounded by a
// box (docs/physics.md, "Analysis definitions").
#include <cstdint>
#include <vector>

#include "sim/core/vec3.hpp"

namespace granbeam::analysis {

struct VoronoiVolumes {
  std::vector<double> cell_volume;        // m^3, per particle
  std::vector<double> volume_fraction;    // (4/3) pi R^3 / cell volume
  std::vector<std::uint8_t> on_boundary;  // 1 = a face of the cell lies on the box
  double total_volume = 0.0;              // sum of cell volumes, m^3
  double container_volume = 0.0;          // box volume, m^3
};

// Every centre must lie inside [lo, hi]; throws std::invalid_argument otherwise or when voro++
// cannot compute a cell.
VoronoiVolumes radical_voronoi(const std::vector<Vec3>& position, const std::vector<double>& radius,
                               const Vec3& lo, const Vec3& hi);

}  // namespace granbeam::analysis
