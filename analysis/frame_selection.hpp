#pragma once
// Which frames of a bending run an analysis compares: frames a strain increment apart (the bend
// stage writes frames at fixed nominal strain), and the pair nearest a stress (d2min and
// displacement --at-sigma; docs/analysis.md).
#include <cstddef>
#include <optional>
#include <vector>

#include "analysis/granbeam_file.hpp"

namespace granbeam::analysis {

// Nominal strain between consecutive frames: the beam config's bend.output_strain, or
// docs/beam-format.md's default 1e-4 where it does not set it.
inline constexpr double kDefaultFrameStrain = 1e-4;
double bend_frame_strain(const GranbeamFile& f);

// frame_stride(bend_frame_strain(f), increment); throws InputError naming the file.
std::size_t run_frame_stride(const GranbeamFile& f, double increment);

struct FramePair {
  std::size_t ref = 0, cur = 0;  // frame indices, ref < cur
};

// Among the frame pairs (k, k + stride) whose later frame is still on the first loading branch
// (direction sampled at its time >= 0; an empty direction: every pair), the one whose mean sigma
// (sigma sampled at the two frame times) is nearest at_sigma; the earliest of equally near pairs.
// Empty when no pair has a finite distance (fewer frames than stride + 1).
std::optional<FramePair> nearest_sigma_pair(const std::vector<double>& frame_times,
                                            const Series& sigma, const Series& direction,
                                            std::size_t stride, double at_sigma);

// --at-sigma: sets ref_frame and frame to nearest_sigma_pair over the run's frames, the stride
// from `increment`; a NaN at_sigma leaves them as given. Throws InputError naming the file when it
// is not a bending run or has fewer frames than one increment.
void select_sigma_pair(const GranbeamFile& f, double at_sigma, double increment, long& ref_frame,
                       long& frame);

}  // namespace granbeam::analysis
