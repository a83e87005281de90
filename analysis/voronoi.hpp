#pragma once
// Local volume fraction from radical (power) Voronoi cells, voro++ container_poly bounded by a
// box or by the membrane (docs/physics.md, "Analysis definitions").
#include <array>
#include <cstdint>
#include <vector>

#include "analysis/granbeam_file.hpp"
#include "sim/core/vec3.hpp"

namespace granbeam::analysis {

struct VoronoiVolumes {
  std::vector<double> cell_volume;        // m^3, per particle
  std::vector<double> volume_fraction;    // (4/3) pi R^3 / cell volume
  std::vector<std::uint8_t> on_boundary;  // 1 = a face of the cell lies on the box or membrane
  double total_volume = 0.0;              // sum of cell volumes, m^3
  double container_volume = 0.0;          // box volume, or the membrane's enclosed volume, m^3
  std::size_t boundary_cells = 0;         // cells with on_boundary
  std::size_t box_cells = 0;  // cells reaching the container box (membrane-bounded: should be 0)
};

// Every centre must lie inside [lo, hi]; throws std::invalid_argument otherwise or when voro++
// cannot compute a cell.
VoronoiVolumes radical_voronoi(const std::vector<Vec3>& position, const std::vector<double>& radius,
                               const Vec3& lo, const Vec3& hi);

// The same, bounded by a closed triangulated membrane (triangles outward oriented, as the
// engine's): the container is the vertices' bounding box, and each cell is cut by the local
// supporting planes of the membrane near its centre: for every triangle within `reach` of it, the
// plane with the membrane's smoothed normal there (area-weighted over the triangles within
// `window`) through the outermost vertex within 2 `window` along that normal, when the centre lies
// inside it. These planes bridge the valleys the skin forms between the outer grains and follow
// the beam's curvature on scales above `window`. Exact for a convex polyhedral membrane (e.g. a
// box: a plane near an edge is a chamfer through it); elsewhere the cells of the grains touching
// the membrane are approximate, and they are the ones flagged on_boundary (a face on such a plane
// or on the box). container_volume is the membrane's enclosed volume.
VoronoiVolumes radical_voronoi_in_membrane(
    const std::vector<Vec3>& position, const std::vector<double>& radius,
    const std::vector<Vec3>& vertex, const std::vector<std::array<std::uint32_t, 3>>& triangle,
    double reach, double window);

// The radical Voronoi cells of one frame of a run file, bounded by that frame's membrane
// (radical_voronoi_in_membrane, reach and window 1.5 d_mean); files without membrane frames: the
// centres' bounding box grown by the largest radius. `container` says which. Throws InputError
// naming the file.
VoronoiVolumes frame_voronoi(const GranbeamFile& f, long frame, std::string& container);

}  // namespace granbeam::analysis
