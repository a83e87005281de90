#pragma once
// Confining pressure (docs/physics.md, "Membrane"): every triangle gets A_T dp n_T pointing inward,
// one third per vertex, with dp(t) a linear ramp from dp_initial (until start_time) to
// dp_target (from start_time + ramp_time on). dp > 0 is a vacuum inside.
#include <algorithm>

#include "sim/core/effect.hpp"
#include "sim/membrane/membrane_geometry.hpp"

namespace granbeam {

struct PressureRamp {
  double dp_initial = 0.0;  // Pa
  double dp_target = 0.0;   // Pa
  double start_time = 0.0;  // s
  double ramp_time = 0.0;   // s; 0 = a step at start_time

  double at(double t) const {
    if (t < start_time) return dp_initial;
    if (!(ramp_time > 0.0) || t >= start_time + ramp_time) return dp_target;
    return dp_initial + (dp_target - dp_initial) * ((t - start_time) / ramp_time);
  }
};

class MembranePressure final : public Effect {
 public:
  explicit MembranePressure(PressureRamp ramp) : ramp_(ramp) {}
  std::string name() const override { return "membrane_pressure"; }

  void add_forces(State& s, Workspace&) override {
    MembraneState& m = s.membrane;
    const double third = -ramp_.at(s.time) / 3.0;
    for (std::size_t t = 0; t + 2 < m.triangles.size(); t += 3) {
      const std::uint32_t a = m.triangles[t], b = m.triangles[t + 1], c = m.triangles[t + 2];
      const Vec3 f = area_vector(m.position[a], m.position[b], m.position[c]) * third;
      m.force[a] += f;
      m.force[b] += f;
      m.force[c] += f;
    }
  }

  std::vector<Observable> observables(const State& s) const override {
    const MembraneState& m = s.membrane;
    Vec3 total;
    double area = 0.0;
    const double dp = ramp_.at(s.time);
    for (std::size_t t = 0; t + 2 < m.triangles.size(); t += 3) {
      const Vec3 av = area_vector(m.position[m.triangles[t]], m.position[m.triangles[t + 1]],
                                  m.position[m.triangles[t + 2]]);
      total -= av * dp;
      area += norm(av);
    }
    return {{"membrane/pressure", "Pa", {dp}},
            {"membrane/pressure_force", "N", {total.x, total.y, total.z}},
            {"membrane/area", "m^2", {area}}};
  }

  const PressureRamp& ramp() const { return ramp_; }

 private:
  PressureRamp ramp_;
};

}  // namespace granbeam
