#pragma once
// The displacement field of a bending run between two frames (docs/physics.md, "Analysis
// definitions"; granbeam-analyze displacement): where the beam's centre is and how it moved, the
// neutral plane of the relative displacement, and the grid the field is coarse grained on.
#include <string>
#include <vector>

#include "analysis/coarse_grain.hpp"
#include "sim/core/vec3.hpp"

namespace granbeam::analysis {

// docs/beam-format.md's beam.length, for files whose beam config does not set it.
inline constexpr double kDefaultBeamLength = 0.40;  // m

struct BeamCentre {
  Vec3 point;          // x_c: the midspan point in the earlier frame
  Vec3 motion;         // u_c: the beam's coarse-grained displacement there
  double length = 0;   // L, m
  std::string source;  // how x_c was found when not from a set beam.length ("" when it was)
};

// The beam's midspan point in `before` (beam_midspan_centre: x = L/2, y = 0, the grains'
// mid-height at x = L/2, within d_mean) and its motion to `after` (beam_motion_at, kernel width
// d_mean). `length` is beam.length, NaN when unset: then kDefaultBeamLength, and where no grain
// lies near its midspan (not a beam of the stages) the centre of before's bounding box. Throws
// std::invalid_argument: "no grain within d_mean of x = L/2 = ... m" for a set length, or the
// motion's error for the bounding-box centre.
BeamCentre locate_beam_centre(const std::vector<Vec3>& before, const std::vector<Vec3>& after,
                              double length, double d_mean);

struct BeamNeutralPlane {
  NeutralPlane plane;  // in the normalised local height xi
  double h;            // m: plane.xi times the mean local half thickness (NaN: no grain used)
};

// The neutral plane of the x component of the relative displacement (neutral_plane, 10 bins) over
// the grains away from the centre and the ends, d_mean <= |x - x_c| <= L/2 - 2 d_mean, where the
// beam bends as a beam; the local height from slabs of 4 d_mean along x (local_height).
BeamNeutralPlane beam_neutral_plane(const std::vector<Vec3>& position,
                                    const std::vector<double>& radius,
                                    const std::vector<Vec3>& displacement, const BeamCentre& c,
                                    double d_mean);

// Grid nodes lo + (i, j, k) spacing within [lo, hi] (1e-12 m of slack at the top, so that a box
// spanning whole spacings keeps its far nodes), x fastest, then y, then z.
std::vector<Vec3> grid_nodes(const Vec3& lo, const Vec3& hi, double spacing);

}  // namespace granbeam::analysis
