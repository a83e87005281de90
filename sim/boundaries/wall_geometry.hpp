#pragma once
// Geometry of rigid walls: overlap and unit normal (pointing from the wall to the particle).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "sim/core/state.hpp"

namespace granbeam {

enum class WallMotion { Fixed, Prescribed, Servo };

// What a wall touches (scene key acts_on): grains, membrane vertices (small frictionless spheres
// of radius vertex_radius, docs/physics.md "Membrane"), or both.
struct WallTargets {
  bool particles = true;
  bool membrane = false;
  double vertex_radius = 3.0e-4;  // m
  int membrane_material = 0;
};

// A plane wall: static, moving at a prescribed velocity, or a force servo along its normal.
struct PlaneSpec {
  std::string label;  // "plane_0", ...
  int material = 0;
  WallMotion motion = WallMotion::Fixed;
  double servo_target_force = 0.0;  // N, compressive load the wall should carry
  double servo_gain = 0.0;          // m/(s N): normal speed per newton of load error
  double servo_max_speed = 0.0;     // m/s
  WallTargets acts_on;

  using WallState = PlaneState;
  static std::vector<PlaneState>& walls(State& s) { return s.planes; }
  static const std::vector<PlaneState>& walls(const State& s) { return s.planes; }
  static std::vector<ContactHistory>& history(State& s) { return s.plane_history; }
  static const std::vector<ContactHistory>& history(const State& s) { return s.plane_history; }
  static constexpr const char* kFamily = "planes";

  // Overlap of a sphere (x, R) with the half-space behind the plane.
  double overlap(const PlaneState& w, const Vec3& x, double r, Vec3& n) const {
    n = w.normal;
    return r - dot(x - w.point, w.normal);
  }
};

// The cycloidal velocity ramp: velocity fraction S(tau) = tau - sin(2 pi tau) / (2 pi) for
// tau = (t - t0) / T in [0, 1] (0 before, 1 after), so the acceleration (1 - cos 2 pi tau) / T
// starts and ends at zero, and the distance covered, in units of the final speed times T:
// D(tau) = tau^2 / 2 + (cos 2 pi tau - 1) / (4 pi^2), D(1) = 1/2, D = tau - 1/2 beyond.
// A load that rises this way excites the modes of the loaded body far less than a sudden start:
// the residual oscillation of a mode of period P falls off as (P / T)^3 (docs/physics.md).
inline double velocity_ramp_fraction(double tau) {
  if (!(tau > 0.0)) return 0.0;
  if (tau >= 1.0) return 1.0;
  return tau - std::sin(2.0 * std::numbers::pi * tau) / (2.0 * std::numbers::pi);
}
inline double velocity_ramp_distance(double tau) {
  if (!(tau > 0.0)) return 0.0;
  if (tau >= 1.0) return tau - 0.5;
  const double tp = 2.0 * std::numbers::pi;
  return 0.5 * tau * tau + (std::cos(tp * tau) - 1.0) / (tp * tp);
}

// A cylinder of radius R_c around an axis; finite cylinders (length > 0) have rounded ends
// (the closest point on the axis segment), which keeps the contact normal continuous.
struct CylinderSpec {
  std::string label;
  int material = 0;
  double radius = 0.0;  // m
  double length = 0.0;  // m, 0 = infinite
  bool inside = false;  // particles inside the cylinder (a container) instead of outside (a rod)
  WallTargets acts_on;
  // Velocity ramp (ramp_time > 0): at rest before ramp_start, then the velocity rises from 0 to
  // ramp_velocity over ramp_time with the cycloidal profile of velocity_ramp_fraction(), then
  // stays (the state's velocity from then on, which a stage may change, e.g. reverse).
  Vec3 ramp_velocity;       // m/s, the velocity at the end of the ramp
  double ramp_start = 0.0;  // s
  double ramp_time = 0.0;   // s, 0: no ramp (constant velocity from the start)

  using WallState = CylinderState;
  static std::vector<CylinderState>& walls(State& s) { return s.cylinders; }
  static const std::vector<CylinderState>& walls(const State& s) { return s.cylinders; }
  static std::vector<ContactHistory>& history(State& s) { return s.cylinder_history; }
  static const std::vector<ContactHistory>& history(const State& s) { return s.cylinder_history; }
  static constexpr const char* kFamily = "cylinders";

  double overlap(const CylinderState& w, const Vec3& x, double r, Vec3& n) const {
    double t = dot(x - w.point, w.axis);
    if (length > 0.0 && !inside) t = std::clamp(t, 0.0, length);
    const Vec3 d = x - (w.point + w.axis * t);
    const double dist = norm(d);
    if (dist == 0.0) {
      n = Vec3{};
      return inside ? r - radius : r + radius;
    }
    n = d * ((inside ? -1.0 : 1.0) / dist);
    return inside ? r + dist - radius : r + radius - dist;
  }
};

}  // namespace granbeam
