#include "sim/core/watchdog.hpp"

#include <cmath>

#include <fmt/format.h>

namespace granbeam {

std::optional<std::string> find_unstable(const State& s, double max_speed) {
  const ParticleArrays& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const char* what = nullptr;
    if (!is_finite(p.position[i]))
      what = "position";
    else if (!is_finite(p.velocity[i]))
      what = "velocity";
    else if (!is_finite(p.angular_velocity[i]))
      what = "angular_velocity";
    else if (!is_finite(p.force[i]))
      what = "force";
    else if (!is_finite(p.torque[i]))
      what = "torque";
    else if (!std::isfinite(p.radius[i]))
      what = "radius";
    if (what)
      return fmt::format("particle id {} has a non-finite {} at step {} (t = {:.6g} s)", p.id[i],
                         what, s.step, s.time);
    const double v = norm(p.velocity[i]);
    if (v > max_speed)
      return fmt::format(
          "particle id {} moves at {:.4g} m/s > run.max_speed = {:.4g} m/s at step "
          "{} (t = {:.6g} s): kinetic energy exploded",
          p.id[i], v, max_speed, s.step, s.time);
  }
  return std::nullopt;
}

}  // namespace granbeam
