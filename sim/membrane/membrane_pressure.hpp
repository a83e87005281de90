#pragma once
// Confining pressure (docs/physics.md, "Membrane"): every triangle gets A_T dp n_T pointing inward,
// one third per vertex, with dp(t) a linear ramp from dp_initial (until start_time) to
// dp_target (from start_time + ramp_time on). dp > 0 is a vacuum inside.
#include <algorithm>

#include <omp.h>

#include "sim/engine/effect.hpp"
#include "sim/membrane/membrane_geometry.hpp"
#include "sim/membrane/vertex_incidence.hpp"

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

  // Each triangle's pressure force, a third on each of its vertices, added in triangle order: on
  // one thread straight to the vertices (no memory held); on several, stored per triangle and
  // added by each vertex in triangle order (VertexIncidence): the same summation order, so the
  // same bits, for any thread count.
  void add_forces(State& s, Workspace&) override {
    MembraneState& m = s.membrane;
    const double third = -ramp_.at(s.time) / 3.0;
    const std::size_t nt = m.triangle_count();
    auto triangle_force = [&](std::size_t t) {
      const std::uint32_t* v = &m.triangles[3 * t];
      return area_vector(m.position[v[0]], m.position[v[1]], m.position[v[2]]) * third;
    };
    if (omp_get_max_threads() == 1) {
      for (std::size_t t = 0; t < nt; ++t) {
        const Vec3 f = triangle_force(t);
        for (int j = 0; j < 3; ++j) m.force[m.triangles[3 * t + j]] += f;
      }
      return;
    }
    incidence_.update(m.triangles, m.size());
    force_.resize(nt);
    const long long ntl = static_cast<long long>(nt);
#pragma omp parallel
    {
#pragma omp for schedule(static)
      for (long long t = 0; t < ntl; ++t) force_[t] = triangle_force(static_cast<std::size_t>(t));
      incidence_.add_to_vertices(m.force, [&](Vec3& f, std::uint32_t k) { f += force_[k / 3]; });
    }
  }

  std::size_t allocated_bytes(const State&) const override {
    return incidence_.allocated_bytes() + force_.capacity() * sizeof(Vec3);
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

  const PressureRamp& ramp() const {
    return ramp_;
  }

 private:
  PressureRamp ramp_;
  // Derived from the mesh (never checkpointed), held only when several threads add the forces:
  // each vertex's triangles, and the triangle forces of the current step.
  VertexIncidence incidence_;
  std::vector<Vec3> force_;
};

}  // namespace granbeam
