#pragma once
// Membrane elasticity (physics.md, "Membrane"): one linear spring per edge, rest length = the
// initial length, k_e = E_m t (A_1 + A_2) / |e|^2, and edge damping
// -2 gamma_m sqrt(m_red k_e) (v_rel . e_hat) e_hat.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "sim/core/effect.hpp"
#include "sim/membrane/membrane_geometry.hpp"

namespace granbeam {

class MembraneEdgeSprings final : public Effect {
 public:
  explicit MembraneEdgeSprings(double damping) : damping_(damping) {}
  std::string name() const override { return "membrane_springs"; }

  void add_forces(State& s, Workspace&) override {
    MembraneState& m = s.membrane;
    const std::size_t ne = m.edge_count();
    // Serial over edges in index order: a fixed summation order for any thread count.
    for (std::size_t e = 0; e < ne; ++e) {
      const std::uint32_t a = m.edges[2 * e], b = m.edges[2 * e + 1];
      const Vec3 d = m.position[b] - m.position[a];
      const double l = norm(d);
      const Vec3 e_hat = d * (1.0 / l);
      const double k = m.stiffness[e];
      const double m_red = m.mass[a] * m.mass[b] / (m.mass[a] + m.mass[b]);
      const double stretch_rate = dot(m.velocity[b] - m.velocity[a], e_hat);
      // Force on a: the spring pulls a towards b when stretched; damping opposes stretching.
      const double f =
          k * (l - m.rest_length[e]) + 2.0 * damping_ * std::sqrt(m_red * k) * stretch_rate;
      const Vec3 fa = e_hat * f;
      m.force[a] += fa;
      m.force[b] -= fa;
    }
  }

  // omega_max^2 = max over free vertices of (sum of incident k_e) / m_v, which is 6 k / m_v on
  // a regular triangular net (physics.md, "Time step": dt <= 0.2 / omega_max).
  std::vector<StabilityLimit> stability_limits(const State& s) const override {
    const MembraneState& m = s.membrane;
    if (m.size() == 0) return {};
    std::vector<double> k_sum(m.size(), 0.0);
    for (std::size_t e = 0; e < m.edge_count(); ++e) {
      k_sum[m.edges[2 * e]] += m.stiffness[e];
      k_sum[m.edges[2 * e + 1]] += m.stiffness[e];
    }
    double w2 = 0.0;
    for (std::size_t i = 0; i < m.size(); ++i)
      if (!m.fixed[i]) w2 = std::max(w2, k_sum[i] / m.mass[i]);
    if (!(w2 > 0.0)) return {};
    const double dt = 0.2 / std::sqrt(w2);
    return {
        {name(),
         fmt::format("edge springs, omega_max = {:.4g} rad/s (dt <= 0.2/omega_max)", std::sqrt(w2)),
         dt, dt}};
  }

  double potential_energy(const State& s, const Workspace&) const override {
    const MembraneState& m = s.membrane;
    double e = 0.0;
    for (std::size_t k = 0; k < m.edge_count(); ++k) {
      const double dl =
          norm(m.position[m.edges[2 * k + 1]] - m.position[m.edges[2 * k]]) - m.rest_length[k];
      e += 0.5 * m.stiffness[k] * dl * dl;
    }
    return e;
  }

  std::vector<Observable> observables(const State& s) const override {
    const MembraneState& m = s.membrane;
    double ke = 0.0;
    for (std::size_t i = 0; i < m.size(); ++i) ke += 0.5 * m.mass[i] * norm2(m.velocity[i]);
    Workspace none;
    return {{"membrane/kinetic_energy", "J", {ke}},
            {"membrane/elastic_energy", "J", {potential_energy(s, none)}},
            {"membrane/enclosed_volume", "m^3", {enclosed_volume(m.position, m.triangles)}}};
  }

  double damping() const { return damping_; }

 private:
  double damping_;  // gamma_m
};

}  // namespace granbeam
