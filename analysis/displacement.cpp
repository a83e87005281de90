#include "analysis/displacement.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "analysis/pairs.hpp"
#include "analysis/windows.hpp"

namespace granbeam::analysis {

BeamCentre locate_beam_centre(const std::vector<Vec3>& before, const std::vector<Vec3>& after,
                              double length, double d_mean) {
  BeamCentre c;
  const bool length_set = !std::isnan(length);
  c.length = length_set ? length : kDefaultBeamLength;
  c.source = length_set ? "" : " (beam.length unset: its default)";
  try {
    c.point = beam_midspan_centre(before, c.length, d_mean);
    c.motion = beam_motion_at(before, after, c.point, d_mean);
    return c;
  } catch (const std::invalid_argument&) {
    if (length_set)
      throw std::invalid_argument(
          fmt::format("no grain within d_mean of x = L/2 = {:.6g} m", 0.5 * c.length));
  }
  // Not a beam of the stages (no beam config): the reference frame's bounding-box centre.
  Vec3 lo, hi;
  bounding_box(before, lo, hi);
  c.point = 0.5 * (lo + hi), c.length = hi.x - lo.x;
  c.source =
      " (no beam config and no grain near x = 0.2 m: the centre of the reference frame's "
      "bounding box)";
  c.motion = beam_motion_at(before, after, c.point, d_mean);
  return c;
}

BeamNeutralPlane beam_neutral_plane(const std::vector<Vec3>& position,
                                    const std::vector<double>& radius,
                                    const std::vector<Vec3>& displacement, const BeamCentre& c,
                                    double d_mean) {
  const LocalHeight lh = local_height(position, radius, 4.0 * d_mean);
  const std::size_t n = position.size();
  std::vector<double> xi(n), ux(n);
  std::vector<std::uint8_t> use(n);
  double half = 0.0, used = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    xi[i] = lh.half_thickness[i] > 0 ? lh.h[i] / lh.half_thickness[i] : 0.0;
    ux[i] = displacement[i].x;
    const double ax = std::abs(position[i].x - c.point.x);
    use[i] = ax >= d_mean && ax <= 0.5 * c.length - 2.0 * d_mean;
    if (use[i]) half += lh.half_thickness[i], used += 1;
  }
  BeamNeutralPlane np;
  np.plane = neutral_plane(xi, ux, use, 10);
  np.h = used > 0 ? np.plane.xi * half / used : std::numeric_limits<double>::quiet_NaN();
  return np;
}

std::vector<Vec3> grid_nodes(const Vec3& lo, const Vec3& hi, double spacing) {
  if (!(spacing > 0.0)) throw std::invalid_argument("grid: spacing must be positive");
  // Accumulated steps, as the tables have always been written (bit for bit the same nodes).
  std::vector<Vec3> q;
  for (double z = lo.z; z <= hi.z + 1e-12; z += spacing)
    for (double y = lo.y; y <= hi.y + 1e-12; y += spacing)
      for (double x = lo.x; x <= hi.x + 1e-12; x += spacing) q.push_back({x, y, z});
  return q;
}

}  // namespace granbeam::analysis
