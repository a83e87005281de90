#pragma once
// Coarse-grained displacement field with a truncated Gaussian kernel (docs/physics.md, "Analysis
// definitions"; the paper's appendix "Coarse grained displacement").
#include <cstdint>
#include <vector>

#include "sim/core/vec3.hpp"

namespace granbeam::analysis {

struct CoarseField {
  std::vector<Vec3> value;      // sum_i w_i u_i phi_i / sum_i w_i phi_i (zero where no particle)
  std::vector<double> density;  // sum_i w_i phi_i: number (or mass) density, 1/m^3 (or kg/m^3)
};

// Kernel phi(r) = exp(-|r|^2 / (2 w^2)) / Z for |r| < 3 w, Z its integral over that ball (so the
// density integrates to the particle count). weight may be empty (number weighting) or per
// particle (e.g. masses).
CoarseField coarse_grain(const std::vector<Vec3>& position, const std::vector<Vec3>& value,
                         const std::vector<double>& weight, const std::vector<Vec3>& query,
                         double width);

// The paper's displacement relative to the beam centre, made relative to the centre's own motion:
// dr_i = (x_i(t) - x_i(t') - u_c) (element-wise *) (x_i(t) - x_c(t)) / |x_i(t) - x_c(t)|, with
// x_c(t) = centre + u_c. `centre` is the beam's midspan point in the `before` frame
// (beam_midspan_centre, docs/physics.md), `centre_motion` u_c the beam's displacement there
// (beam_motion_at; zero: the paper's formula as printed, with a fixed centre).
std::vector<Vec3> centre_relative_displacement(const std::vector<Vec3>& before,
                                               const std::vector<Vec3>& after, const Vec3& centre,
                                               const Vec3& centre_motion = {});

// The beam's displacement at `point`: the displacements x_i(after) - x_i(before) coarse grained
// at `point` with the kernel of coarse_grain (width w) over the `before` positions. Throws
// std::invalid_argument when no grain lies within 3 w of the point.
Vec3 beam_motion_at(const std::vector<Vec3>& before, const std::vector<Vec3>& after,
                    const Vec3& point, double width);

// The beam's midspan point in a frame: x = length / 2, y = 0 (the paper's "(x, y) = (L/2, 0)")
// and z midway between the lowest and highest grain centre within `width` of x = L/2 (the beam's
// mid-plane there, wherever the deflection has taken it). Throws std::invalid_argument when no
// grain lies within `width` of x = L/2.
Vec3 beam_midspan_centre(const std::vector<Vec3>& position, double length, double width);

// Neutral plane of a displacement field: the per-grain values v_i (the x component of the
// relative displacement: < 0 towards the centre, compression) are averaged in `bins` bins of the
// normalised local height xi in [-1, 1] (grains with use[i] != 0); xi is where the bin means change
// sign from negative (above) to non-negative (below), the first such change scanning down from the
// top, interpolated linearly between bin centres (NaN: none). crossings counts all sign changes
// between consecutive non-empty bins (1 for a clean profile).
struct NeutralPlane {
  double xi = 0.0;
  int crossings = 0;
  std::vector<double> xi_centre, mean_value, count;  // the profile, per bin
};
NeutralPlane neutral_plane(const std::vector<double>& xi, const std::vector<double>& value,
                           const std::vector<std::uint8_t>& use, int bins);

}  // namespace granbeam::analysis
