#pragma once
// Helpers of the D_min analyses over a bending run (docs/physics.md, "Analysis definitions"): the
// frame stride that gives a fixed strain increment, sigma intervals of fixed width, the local
// height of every particle between the beam's top and bottom faces, and height profiles.
#include <cstddef>
#include <vector>

#include "sim/core/vec3.hpp"

namespace granbeam::analysis {

// The paper's snapshot separation as a strain: 2.5 s at its rod speed of 0.2 mm/s is 0.5 mm of rod
// travel, epsilon = dz 108 h / (23 L^2) with its h = 0.04 m and L = 0.40 m: 5.87e-4
// (docs/physics.md, "Analysis definitions").
inline constexpr double kPaperSeparationTime = 2.5, kPaperRodSpeed = 2.0e-4;  // s, m/s
inline constexpr double kPaperHeight = 0.04, kPaperLength = 0.40;             // m
inline constexpr double kPaperSnapshotStrain = kPaperSeparationTime * kPaperRodSpeed * 108.0 *
                                               kPaperHeight / (23.0 * kPaperLength * kPaperLength);

// Frames k and k + stride are `increment` apart in nominal strain when consecutive frames are
// `frame_strain` apart (the bend stage writes frames at fixed nominal strain, bend.output_strain):
// stride = round(increment / frame_strain), at least 1. Throws std::invalid_argument unless both
// are positive.
std::size_t frame_stride(double frame_strain, double increment);

// Index of the sigma interval [w width, (w + 1) width) holding sigma.
long sigma_window(double sigma, double width);

struct LocalHeight {
  std::vector<double> h;               // m, z minus the local mid-plane
  std::vector<double> half_thickness;  // m, half the local distance between the faces
};

// The beam is cut along x into slabs of `slab_width` centred on x_min + k slab_width; in each slab
// the top face is the highest z_i + R_i and the bottom face the lowest z_i - R_i of its particles
// (the grain surface, where the membrane lies), the mid-plane halfway. h_i = z_i - mid-plane, so h
// > 0 is nearer the top face (compression) and h < 0 nearer the bottom face (tension).
LocalHeight local_height(const std::vector<Vec3>& position, const std::vector<double>& radius,
                         double slab_width);

// Accumulates values over bins of the normalised height xi = h / half_thickness in [-1, 1].
class HeightProfile {
 public:
  explicit HeightProfile(int bins);
  void add(double xi, double h, double value);
  int bins() const { return static_cast<int>(count_.size()); }
  double xi_centre(int b) const;
  double count(int b) const { return count_[b]; }
  double mean_h(int b) const;      // NaN for an empty bin
  double mean_value(int b) const;  // NaN for an empty bin

 private:
  std::vector<double> count_, sum_h_, sum_v_;
};

}  // namespace granbeam::analysis
