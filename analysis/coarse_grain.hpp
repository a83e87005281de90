#pragma once
// Coarse-grained displacement field with a truncated Gaussian kernel (docs/physics.md, "Analysis
// definitions"; the paper's appendix "Coarse grained displacement").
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

// The paper's displacement relative to the beam centre:
// dr_i = (x_i(t) - x_i(t - dt)) (element-wise *) (x_i(t) - centre) / |x_i(t) - centre|.
std::vector<Vec3> centre_relative_displacement(const std::vector<Vec3>& before,
                                               const std::vector<Vec3>& after, const Vec3& centre);

}  // namespace granbeam::analysis
