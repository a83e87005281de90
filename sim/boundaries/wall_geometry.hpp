#pragma once
// Geometry of rigid walls: overlap and unit normal (pointing from the wall to the particle).
#include <algorithm>
#include <cmath>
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

// A cylinder of radius R_c around an axis; finite cylinders (length > 0) have rounded ends
// (the closest point on the axis segment), which keeps the contact normal continuous.
struct CylinderSpec {
  std::string label;
  int material = 0;
  double radius = 0.0;  // m
  double length = 0.0;  // m, 0 = infinite
  bool inside = false;  // particles inside the cylinder (a container) instead of outside (a rod)
  WallTargets acts_on;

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
