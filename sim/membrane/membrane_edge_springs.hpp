#pragma once
// Membrane elasticity (docs/physics.md, "Membrane"): one linear spring per edge, rest length = the
// initial length, k_e = E_m t (A_1 + A_2) / |e|^2, and edge damping
// -2 gamma_m sqrt(m_red k_e) (v_rel . e_hat) e_hat.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <omp.h>

#include "sim/core/simd.hpp"
#include "sim/engine/effect.hpp"
#include "sim/membrane/membrane_geometry.hpp"
#include "sim/membrane/vertex_incidence.hpp"

namespace granbeam {

class MembraneEdgeSprings final : public Effect {
 public:
  explicit MembraneEdgeSprings(double damping) : damping_(damping) {}
  std::string name() const override { return "membrane_springs"; }

  // Edge forces W at a time with the vector type of the contact kernels (the same IEEE
  // operations as edge_force, lane by lane: same bits), added to the vertices in edge order. On
  // one thread each group's forces go straight to its vertices (nothing held but the edges'
  // damping roots); on several, the
  // forces are stored per edge and each vertex adds its edges' in edge order (VertexIncidence):
  // the same summation order, so the same bits, for any thread count and vector width.
  void add_forces(State& s, Workspace&) override {
    MembraneState& m = s.membrane;
    const std::size_t ne = m.edge_count();
    update_damping_roots(m);
    const std::size_t groups = ne / W;
    if (omp_get_max_threads() == 1) {
      for (std::size_t e = 0; e < groups * W; e += W) {
        alignas(64) std::uint32_t ia[W], ib[W];
        alignas(64) double fx[W], fy[W], fz[W];
        group_forces(m, e, ia, ib, fx, fy, fz);
        for (int q = 0; q < W; ++q) {
          const Vec3 fa{fx[q], fy[q], fz[q]};
          m.force[ia[q]] += fa;
          m.force[ib[q]] -= fa;
        }
      }
      for (std::size_t e = groups * W; e < ne; ++e) {
        const std::uint32_t a = m.edges[2 * e], b = m.edges[2 * e + 1];
        const Vec3 fa = edge_force(m, e, a, b);
        m.force[a] += fa;
        m.force[b] -= fa;
      }
      return;
    }
    incidence_.update(m.edges, m.size());
    force_.resize(ne);
    const long long ng = static_cast<long long>(groups);
#pragma omp parallel
    {
#pragma omp for schedule(static)
      for (long long g = 0; g < ng; ++g) {
        const std::size_t e = static_cast<std::size_t>(g) * W;
        alignas(64) std::uint32_t ia[W], ib[W];
        alignas(64) double fx[W], fy[W], fz[W];
        group_forces(m, e, ia, ib, fx, fy, fz);
        for (int q = 0; q < W; ++q) force_[e + q] = {fx[q], fy[q], fz[q]};
      }
#pragma omp single
      for (std::size_t e = groups * W; e < ne; ++e)
        force_[e] = edge_force(m, e, m.edges[2 * e], m.edges[2 * e + 1]);
      // Vertex a of edge e gets +f_e, vertex b gets -f_e (entries 2e and 2e + 1).
      incidence_.add_to_vertices(m.force, [&](Vec3& f, std::uint32_t k) {
        if (k & 1u)
          f -= force_[k >> 1];
        else
          f += force_[k >> 1];
      });
    }
  }

  std::size_t allocated_bytes(const State&) const override {
    return incidence_.allocated_bytes() + force_.capacity() * sizeof(Vec3) +
           root_.capacity() * sizeof(double);
  }

  // The force on vertex a of edge e = (a, b): the spring pulls a towards b when stretched;
  // damping opposes stretching. The scalar reference of the vector loop above.
  Vec3 edge_force(const MembraneState& m, std::size_t e, std::uint32_t a, std::uint32_t b) const {
    const Vec3 d = m.position[b] - m.position[a];
    const double l = norm(d);
    const Vec3 e_hat = d * (1.0 / l);
    const double k = m.stiffness[e];
    const double stretch_rate = dot(m.velocity[b] - m.velocity[a], e_hat);
    const double f =
        k * (l - m.rest_length[e]) + 2.0 * damping_ * damping_root(m, e, a, b) * stretch_rate;
    return e_hat * f;
  }

  // omega_max^2 = max over free vertices of (sum of incident k_e) / m_v, which is 6 k / m_v on
  // a regular triangular net (docs/physics.md, "Time step": dt <= 0.2 / omega_max).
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

  double damping() const {
    return damping_;
  }

 private:
  using V = simd::Vd;
  static constexpr int W = V::kWidth;

  // sqrt(m_red k_e) of edge e = (a, b), m_red = m_a m_b / (m_a + m_b).
  static double damping_root(const MembraneState& m, std::size_t e, std::uint32_t a,
                             std::uint32_t b) {
    const double m_red = m.mass[a] * m.mass[b] / (m.mass[a] + m.mass[b]);
    return std::sqrt(m_red * m.stiffness[e]);
  }
  // The edges' sqrt(m_red k_e), computed once per mesh (masses and stiffnesses are fixed when
  // the mesh is made): a division and a square root per edge and step saved, a quarter of the
  // springs' arithmetic.
  void update_damping_roots(const MembraneState& m) {
    const std::size_t ne = m.edge_count();
    if (root_.size() == ne && root_mass_ == m.mass.data() && root_stiffness_ == m.stiffness.data())
      return;
    root_.resize(ne);
    for (std::size_t e = 0; e < ne; ++e)
      root_[e] = damping_root(m, e, m.edges[2 * e], m.edges[2 * e + 1]);
    root_mass_ = m.mass.data(), root_stiffness_ = m.stiffness.data();
  }

  // The forces on vertex a of edges e .. e + W - 1 (their vertices go to ia, ib).
  void group_forces(const MembraneState& m, std::size_t e, std::uint32_t* ia, std::uint32_t* ib,
                    double* fx, double* fy, double* fz) const {
    const double* x = &m.position.data()->x;
    const double* v = &m.velocity.data()->x;
    for (int l = 0; l < W; ++l) ia[l] = m.edges[2 * (e + l)], ib[l] = m.edges[2 * (e + l) + 1];
    V ax, ay, az, bx, by, bz;
    simd::load_vec3s(x, ia, ax, ay, az);
    simd::load_vec3s(x, ib, bx, by, bz);
    const V dx = bx - ax, dy = by - ay, dz = bz - az;
    const V l = simd::sqrt(dx * dx + dy * dy + dz * dz);
    const V inv_l = V(1.0) / l;
    const V ex = dx * inv_l, ey = dy * inv_l, ez = dz * inv_l;
    const V k = V::load(m.stiffness.data() + e);
    simd::load_vec3s(v, ia, ax, ay, az);
    simd::load_vec3s(v, ib, bx, by, bz);
    const V rate = (bx - ax) * ex + (by - ay) * ey + (bz - az) * ez;
    const V f = k * (l - V::load(m.rest_length.data() + e)) +
                V(2.0 * damping_) * V::load(root_.data() + e) * rate;
    (ex * f).store(fx), (ey * f).store(fy), (ez * f).store(fz);
  }

  double damping_;  // gamma_m
  // Derived from the mesh (never checkpointed), held only when several threads add the forces:
  // each vertex's edges, and the edge forces of the current step.
  VertexIncidence incidence_;
  std::vector<Vec3> force_;
  // Per edge sqrt(m_red k_e), and the mass and stiffness arrays it was computed from.
  std::vector<double> root_;
  const double* root_mass_ = nullptr;
  const double* root_stiffness_ = nullptr;
};

}  // namespace granbeam
