#include "analysis/frame_selection.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/windows.hpp"
#include "sim/core/error.hpp"

namespace granbeam::analysis {

double bend_frame_strain(const GranbeamFile& f) {
  const double s = optional_config_number(f, "bend.output_strain");
  return std::isnan(s) ? kDefaultFrameStrain : s;
}

std::size_t run_frame_stride(const GranbeamFile& f, double increment) {
  try {
    return frame_stride(bend_frame_strain(f), increment);
  } catch (const std::invalid_argument& e) {
    throw InputError(f.path() + ": " + e.what());
  }
}

std::optional<FramePair> nearest_sigma_pair(const std::vector<double>& frame_times,
                                            const Series& sigma, const Series& direction,
                                            std::size_t stride, double at_sigma) {
  double best = std::numeric_limits<double>::infinity();
  std::optional<FramePair> pair;
  for (std::size_t k = 0; k + stride < frame_times.size(); ++k) {
    if (!direction.value.empty() && value_at_time(direction, frame_times[k + stride]) < 0.0) break;
    const double s = 0.5 * (value_at_time(sigma, frame_times[k]) +
                            value_at_time(sigma, frame_times[k + stride]));
    if (std::abs(s - at_sigma) < best) best = std::abs(s - at_sigma), pair = {k, k + stride};
  }
  return pair;
}

void select_sigma_pair(const GranbeamFile& f, double at_sigma, double increment, long& ref_frame,
                       long& frame) {
  if (std::isnan(at_sigma)) return;
  (void)f.observable("epsilon");  // a bending run: names the file when the curve is missing
  const Series sigma = f.observable("sigma");
  const Series direction =
      f.has_observable("loading_direction") ? f.observable("loading_direction") : Series{};
  const std::size_t stride = run_frame_stride(f, increment);
  const auto pair = nearest_sigma_pair(f.frame_times(), sigma, direction, stride, at_sigma);
  if (!pair) throw InputError(f.path() + ": fewer frames than one strain increment");
  ref_frame = static_cast<long>(pair->ref), frame = static_cast<long>(pair->cur);
}

}  // namespace granbeam::analysis
