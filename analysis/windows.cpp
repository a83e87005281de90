#include "analysis/windows.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace granbeam::analysis {

std::size_t frame_stride(double frame_strain, double increment) {
  if (!(frame_strain > 0.0) || !(increment > 0.0))
    throw std::invalid_argument("frame stride: strain increments must be positive");
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(increment / frame_strain)));
}

long sigma_window(double sigma, double width) {
  return static_cast<long>(std::floor(sigma / width));
}

LocalHeight local_height(const std::vector<Vec3>& position, const std::vector<double>& radius,
                         double slab_width) {
  const std::size_t n = position.size();
  if (radius.size() != n) throw std::invalid_argument("local height: positions and radii differ");
  if (!(slab_width > 0.0)) throw std::invalid_argument("local height: slab width must be positive");
  LocalHeight out;
  if (n == 0) return out;
  double x_lo = position[0].x;
  for (const Vec3& p : position) x_lo = std::min(x_lo, p.x);
  std::vector<long> slab(n);
  long slabs = 0;
  for (std::size_t i = 0; i < n; ++i)
    slab[i] = static_cast<long>(std::floor((position[i].x - x_lo) / slab_width + 0.5)),
    slabs = std::max(slabs, slab[i] + 1);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> top(static_cast<std::size_t>(slabs), -inf),
      bottom(static_cast<std::size_t>(slabs), inf);
  for (std::size_t i = 0; i < n; ++i) {
    const auto s = static_cast<std::size_t>(slab[i]);
    top[s] = std::max(top[s], position[i].z + radius[i]);
    bottom[s] = std::min(bottom[s], position[i].z - radius[i]);
  }
  out.h.resize(n), out.half_thickness.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto s = static_cast<std::size_t>(slab[i]);
    out.h[i] = position[i].z - 0.5 * (top[s] + bottom[s]);
    out.half_thickness[i] = 0.5 * (top[s] - bottom[s]);
  }
  return out;
}

HeightProfile::HeightProfile(int bins) {
  if (bins < 1) throw std::invalid_argument("height profile: bins must be positive");
  const auto nb = static_cast<std::size_t>(bins);
  count_.assign(nb, 0.0), sum_h_.assign(nb, 0.0), sum_v_.assign(nb, 0.0);
}

void HeightProfile::add(double xi, double h, double value) {
  const int nb = bins();
  const int b = std::clamp(static_cast<int>(std::floor((xi + 1.0) * 0.5 * nb)), 0, nb - 1);
  count_[b] += 1.0, sum_h_[b] += h, sum_v_[b] += value;
}

double HeightProfile::xi_centre(int b) const {
  return -1.0 + (b + 0.5) * 2.0 / bins();
}

double HeightProfile::mean_h(int b) const {
  return count_[b] > 0.0 ? sum_h_[b] / count_[b] : std::numeric_limits<double>::quiet_NaN();
}

double HeightProfile::mean_value(int b) const {
  return count_[b] > 0.0 ? sum_v_[b] / count_[b] : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace granbeam::analysis
