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
    // A finite spin can still carry an infinite rotational energy (omega = 1e300 rad/s).
    const double spin = norm(p.angular_velocity[i]) * p.radius[i];
    if (!(spin <= max_speed))
      return fmt::format(
          "particle id {} spins at a surface speed of {:.4g} m/s > run.max_speed = {:.4g} m/s at "
          "step {} (t = {:.6g} s): kinetic energy exploded",
          p.id[i], spin, max_speed, s.step, s.time);
  }
  // Membrane vertices integrate with the grains: an edge spring net stepped above its limit
  // blows up on its own, and its garbage must not pass for a good state either.
  const MembraneState& m = s.membrane;
  for (std::size_t k = 0; k < m.size(); ++k) {
    const char* what = !is_finite(m.position[k])   ? "position"
                       : !is_finite(m.velocity[k]) ? "velocity"
                       : !is_finite(m.force[k])    ? "force"
                                                   : nullptr;
    if (what)
      return fmt::format("membrane vertex {} has a non-finite {} at step {} (t = {:.6g} s)", k,
                         what, s.step, s.time);
    const double v = norm(m.velocity[k]);
    if (v > max_speed)
      return fmt::format(
          "membrane vertex {} moves at {:.4g} m/s > run.max_speed = {:.4g} m/s at step "
          "{} (t = {:.6g} s): kinetic energy exploded",
          k, v, max_speed, s.step, s.time);
  }
  return std::nullopt;
}

}  // namespace granbeam
