#pragma once
// Grain-membrane contacts (physics.md, "Membrane"): each grain against the triangles, closest
// point on the triangle (face, edge or vertex), exactly one contact per grain and membrane
// patch, the particle normal and tangential laws with the effective material, contact velocity
// and reaction force distributed with the barycentric weights of the contact point.
//
// One contact per patch: a closest point q on an edge or vertex of triangle T is a contact only
// if it is also the closest point of every other triangle containing q (q is then a local
// minimum of the distance over the surface); contacts of one grain with coinciding points (the
// same edge or vertex reported by several triangles) are kept once, by the lowest triangle.
//
// Tangential springs are stored in MembraneState by particle id and contact point; each step a
// contact takes the spring of the grain's previous contact nearest to it (within half the
// grain radius), so the spring survives as the contact slides from one triangle to the next.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "sim/contact/contact_report.hpp"
#include "sim/contact/materials.hpp"
#include "sim/contact/particle_contacts.hpp"
#include "sim/contact/time_scales.hpp"
#include "sim/core/effect.hpp"
#include "sim/membrane/membrane_geometry.hpp"

namespace granbeam {

template <class Normal, class Tangential>
class MembraneContacts final : public Effect, public ContactReport {
 public:
  MembraneContacts(MaterialTable table, int membrane_material, double skin,
                   ContactTimeStepPolicy policy)
      : table_(std::move(table)), material_(membrane_material), skin_(skin), policy_(policy) {}

  std::string name() const override { return "membrane_contacts"; }

  double boundary_travel(const State& s) const override {
    const MembraneState& m = s.membrane;
    if (reference_.size() != m.size()) return std::numeric_limits<double>::infinity();
    double d2 = 0.0;
    for (std::size_t v = 0; v < m.size(); ++v)
      d2 = std::max(d2, norm2(m.position[v] - reference_[v]));
    return std::sqrt(d2);
  }

  void on_rebuild(State& s, const Workspace&) override {
    const MembraneState& m = s.membrane;
    const ParticleArrays& p = s.particles;
    if (adjacent_.size() != m.triangles.size()) build_topology(m);
    reference_ = m.position;
    // Candidates: triangles within R_i + skin of grain i, found through a grid of triangles.
    double r_max = 0.0;
    for (double r : p.radius) r_max = std::max(r_max, r);
    const double reach = r_max + skin_;
    Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
            std::numeric_limits<double>::max()};
    Vec3 hi = -lo;
    for (const Vec3& x : m.position) {
      lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
      hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
    }
    lo -= Vec3{reach, reach, reach};
    hi += Vec3{reach, reach, reach};
    double cell = std::max(reach, 1e-12);
    int n[3];
    const double max_cells = 8.0 * static_cast<double>(m.triangle_count() + p.size()) + 27.0;
    for (;;) {
      for (int a = 0; a < 3; ++a)
        n[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / cell)));
      if (static_cast<double>(n[0]) * n[1] * n[2] <= max_cells) break;
      cell *= 1.26;
    }
    auto axis_cell = [&](double v, int a) {
      return std::clamp(static_cast<int>(std::floor((v - lo[a]) / cell)), 0, n[a] - 1);
    };
    const std::size_t ncell = static_cast<std::size_t>(n[0]) * n[1] * n[2];
    std::vector<std::uint32_t> start(ncell + 1, 0), members;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> cell_tri;  // (cell, triangle)
    for (std::uint32_t t = 0; t < m.triangle_count(); ++t) {
      Vec3 a = m.position[m.triangles[3 * t]], b = a;
      for (int k = 1; k < 3; ++k) {
        const Vec3& x = m.position[m.triangles[3 * t + k]];
        a = {std::min(a.x, x.x), std::min(a.y, x.y), std::min(a.z, x.z)};
        b = {std::max(b.x, x.x), std::max(b.y, x.y), std::max(b.z, x.z)};
      }
      int c0[3], c1[3];
      for (int d = 0; d < 3; ++d)
        c0[d] = axis_cell(a[d] - reach, d), c1[d] = axis_cell(b[d] + reach, d);
      for (int z = c0[2]; z <= c1[2]; ++z)
        for (int y = c0[1]; y <= c1[1]; ++y)
          for (int x = c0[0]; x <= c1[0]; ++x)
            cell_tri.emplace_back(static_cast<std::uint32_t>((z * n[1] + y) * n[0] + x), t);
    }
    for (const auto& ct : cell_tri) ++start[ct.first + 1];
    for (std::size_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
    members.resize(cell_tri.size());
    {
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (const auto& ct : cell_tri) members[fill[ct.first]++] = ct.second;  // ascending t
    }
    offset_.assign(p.size() + 1, 0);
    triangle_.clear();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3& x = p.position[i];
      const std::size_t c =
          (static_cast<std::size_t>(axis_cell(x.z, 2)) * n[1] + axis_cell(x.y, 1)) * n[0] +
          axis_cell(x.x, 0);
      const double cut = p.radius[i] + skin_;
      for (std::uint32_t k = start[c]; k < start[c + 1]; ++k) {
        const std::uint32_t t = members[k];
        const TrianglePoint q = closest_point_on_triangle(x, m.position[m.triangles[3 * t]],
                                                          m.position[m.triangles[3 * t + 1]],
                                                          m.position[m.triangles[3 * t + 2]]);
        if (norm2(x - q.point) < cut * cut) triangle_.push_back(t);
      }
      offset_[i + 1] = static_cast<std::uint32_t>(triangle_.size());
    }
    slot_.assign(triangle_.size(), Slot{});
  }

  void add_forces(State& s, Workspace&) override {
    ParticleArrays& p = s.particles;
    MembraneState& m = s.membrane;
    const double dt = s.dt;
    // Where each grain's springs of the previous step start (history is ordered by particle).
    [[maybe_unused]] std::vector<std::uint32_t>& hb = history_begin_;
    if constexpr (Tangential::kHasHistory) {
      hb.assign(p.size() + 1, 0);
      for (std::uint32_t i : m.contact_particle) ++hb[i + 1];
      for (std::size_t i = 0; i < p.size(); ++i) hb[i + 1] += hb[i];
    }
    const long long n = static_cast<long long>(p.size());
#pragma omp parallel for schedule(dynamic, 64)
    for (long long ii = 0; ii < n; ++ii) grain_contacts(static_cast<std::uint32_t>(ii), p, m, dt);

    // Serial, ordered gather and compaction of the new spring history.
    std::vector<std::uint32_t> h_particle, h_triangle;
    std::vector<Vec3> h_point, h_spring;
    Vec3 total;
    double energy = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::uint32_t k = offset_[i]; k < offset_[i + 1]; ++k) {
        const Slot& c = slot_[k];
        if (!c.active) continue;
        p.force[i] += c.f;
        if constexpr (Tangential::kHasHistory) p.torque[i] += c.torque;
        const std::uint32_t t = triangle_[k];
        for (int j = 0; j < 3; ++j) m.force[m.triangles[3 * t + j]] -= c.f * c.w[j];
        total -= c.f;
        energy += c.energy;
        ++count;
        if constexpr (Tangential::kHasHistory) {
          h_particle.push_back(p.id[i]);
          h_triangle.push_back(t);
          h_point.push_back(c.point);
          h_spring.push_back(c.spring);
        }
      }
    }
    if constexpr (Tangential::kHasHistory) {
      m.contact_particle = std::move(h_particle);
      m.contact_triangle = std::move(h_triangle);
      m.contact_point = std::move(h_point);
      m.contact_spring = std::move(h_spring);
    }
    total_force_ = total;
    energy_ = energy;
    count_ = count;
  }

  std::vector<StabilityLimit> stability_limits(const State& s) const override {
    const ParticleArrays& p = s.particles;
    const MembraneState& m = s.membrane;
    double m_vertex = std::numeric_limits<double>::infinity();
    for (std::size_t v = 0; v < m.size(); ++v)
      if (!m.fixed[v]) m_vertex = std::min(m_vertex, m.mass[v]);
    std::vector<double> r_min(table_.size(), std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < p.size(); ++i)
      r_min[p.material[i]] = std::min(r_min[p.material[i]], p.radius[i]);
    std::vector<StabilityLimit> out;
    for (int a = 0; a < table_.size(); ++a) {
      if (!std::isfinite(r_min[a])) continue;
      // The lightest contact: the smallest grain on a free vertex (barycentric weight 1).
      const double mg =
          table_.material(a).density * 4.0 / 3.0 * std::numbers::pi * std::pow(r_min[a], 3);
      const double m_eff = std::isfinite(m_vertex) ? mg * m_vertex / (mg + m_vertex) : mg;
      const double t_c = hertz_contact_time(
          m_eff, r_min[a], table_.pair(a, material_).effective_modulus, policy_.reference_speed);
      out.push_back(
          {name(),
           fmt::format("Hertz contact time t_c = {:.4g} s of '{}' on the membrane at {:.3g} m/s",
                       t_c, table_.material(a).name, policy_.reference_speed),
           policy_.limit_fraction * t_c, policy_.auto_fraction * t_c});
    }
    return out;
  }

  double potential_energy(const State&, const Workspace&) const override {
    return energy_;
  }

  std::vector<Observable> observables(const State&) const override {
    return {{"membrane/contact_count", "1", {static_cast<double>(count_)}},
            {"membrane/contact_force", "N", {total_force_.x, total_force_.y, total_force_.z}}};
  }

  std::size_t allocated_bytes(const State& s) const override {
    const MembraneState& m = s.membrane;
    return offset_.capacity() * 4 + triangle_.capacity() * 4 + slot_.capacity() * sizeof(Slot) +
           adjacent_.capacity() * 4 + fan_offset_.capacity() * 4 + fan_.capacity() * 4 +
           reference_.capacity() * sizeof(Vec3) + history_begin_.capacity() * 4 +
           m.contact_particle.capacity() * 4 + m.contact_triangle.capacity() * 4 +
           (m.contact_point.capacity() + m.contact_spring.capacity()) * sizeof(Vec3);
  }

  // Candidates of grain i (triangle indices) and whether each is a live contact; for tests.
  std::size_t active_contacts() const {
    return count_;
  }

  // Live contacts of the last force evaluation, in grain order: f . (contact point - centre).
  double love_weber_trace(const State& s) const override {
    const ParticleArrays& p = s.particles;
    double t = 0.0;
    if (offset_.size() != p.size() + 1 || slot_.size() != triangle_.size()) return 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::uint32_t k = offset_[i]; k < offset_[i + 1]; ++k)
        if (slot_[k].active) t += dot(slot_[k].f, slot_[k].point - p.position[i]);
    return t;
  }

 private:
  struct Slot {
    Vec3 f, torque, point, spring;
    double w[3] = {0.0, 0.0, 0.0};
    double distance = 0.0, energy = 0.0;
    std::uint32_t hit = 0, active = 0;
  };

  void build_topology(const MembraneState& m) {
    const std::size_t nt = m.triangle_count();
    adjacent_.assign(3 * nt, kNone);
    std::vector<std::pair<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t>> half;
    for (std::uint32_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = m.triangles[3 * t + k], b = m.triangles[3 * t + (k + 1) % 3];
        half.push_back({{std::min(a, b), std::max(a, b)}, 3 * t + k});
      }
    std::sort(half.begin(), half.end());
    for (std::size_t h = 0; h + 1 < half.size(); ++h)
      if (half[h].first == half[h + 1].first) {
        adjacent_[half[h].second] = half[h + 1].second / 3;
        adjacent_[half[h + 1].second] = half[h].second / 3;
      }
    fan_offset_.assign(m.size() + 1, 0);
    for (std::uint32_t v : m.triangles) ++fan_offset_[v + 1];
    for (std::size_t v = 0; v < m.size(); ++v) fan_offset_[v + 1] += fan_offset_[v];
    fan_.resize(m.triangles.size());
    std::vector<std::uint32_t> fill(fan_offset_.begin(), fan_offset_.end() - 1);
    for (std::uint32_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) fan_[fill[m.triangles[3 * t + k]]++] = t;
  }

  // The slot of triangle t among grain i's candidates, or nullptr.
  const Slot* find(std::uint32_t i, std::uint32_t t) const {
    const auto b = triangle_.begin() + offset_[i], e = triangle_.begin() + offset_[i + 1];
    const auto it = std::lower_bound(b, e, t);
    return it != e && *it == t ? &slot_[it - triangle_.begin()] : nullptr;
  }

  // Whether triangle t (a hit) agrees that q is its closest point.
  bool agrees(std::uint32_t i, std::uint32_t t, const Vec3& q, double tol2) const {
    const Slot* o = find(i, t);
    return !o || !o->hit || norm2(o->point - q) <= tol2;
  }

  void grain_contacts(std::uint32_t i, const ParticleArrays& p, const MembraneState& m, double dt) {
    const Vec3 x = p.position[i];
    const double r = p.radius[i];
    const std::uint32_t k0 = offset_[i], k1 = offset_[i + 1];
    // 1. Closest point on every candidate triangle.
    for (std::uint32_t k = k0; k < k1; ++k) {
      Slot& c = slot_[k];
      const std::uint32_t t = triangle_[k];
      const TrianglePoint q = closest_point_on_triangle(x, m.position[m.triangles[3 * t]],
                                                        m.position[m.triangles[3 * t + 1]],
                                                        m.position[m.triangles[3 * t + 2]]);
      c = Slot{};
      c.point = q.point;
      for (int j = 0; j < 3; ++j) c.w[j] = q.w[j];
      c.distance = norm(x - q.point);
      c.hit = c.distance < r;
    }
    // 2. Local minima only, each once. Coincidence tolerance: far above round-off of the closest
    // point, far below any distance between two distinct contacts of one grain.
    const double tol = 1e-9 * r, tol2 = tol * tol;
    for (std::uint32_t k = k0; k < k1; ++k) {
      Slot& c = slot_[k];
      if (!c.hit) continue;
      const std::uint32_t t = triangle_[k];
      const int zeros = (c.w[0] == 0.0) + (c.w[1] == 0.0) + (c.w[2] == 0.0);
      bool valid = true;
      if (zeros == 1) {  // on the edge opposite the vertex of zero weight
        const int j = c.w[0] == 0.0 ? 1 : (c.w[1] == 0.0 ? 2 : 0);  // edge (j, j+1)
        const std::uint32_t other = adjacent_[3 * t + j];
        if (other != kNone) valid = agrees(i, other, c.point, tol2);
      } else if (zeros == 2) {  // on a vertex: every triangle of its fan must agree
        const int j = c.w[0] != 0.0 ? 0 : (c.w[1] != 0.0 ? 1 : 2);
        const std::uint32_t v = m.triangles[3 * t + j];
        for (std::uint32_t f = fan_offset_[v]; f < fan_offset_[v + 1] && valid; ++f)
          if (fan_[f] != t) valid = agrees(i, fan_[f], c.point, tol2);
      }
      for (std::uint32_t l = k0; l < k && valid; ++l)
        if (slot_[l].active && norm2(slot_[l].point - c.point) <= tol2) valid = false;
      c.active = valid;
    }
    // 3. Forces of the live contacts.
    [[maybe_unused]] std::uint64_t used = 0;  // previous springs already taken (bit per entry)
    for (std::uint32_t k = k0; k < k1; ++k) {
      Slot& c = slot_[k];
      if (!c.active) continue;
      const std::uint32_t t = triangle_[k];
      const std::uint32_t v[3] = {m.triangles[3 * t], m.triangles[3 * t + 1],
                                  m.triangles[3 * t + 2]};
      Vec3 nrm;
      if (c.distance > 0.0) {
        nrm = (x - c.point) * (1.0 / c.distance);
      } else {  // centre on the surface: push inwards
        nrm = normalized(area_vector(m.position[v[0]], m.position[v[1]], m.position[v[2]])) * -1.0;
      }
      const double xi = r - c.distance;
      const double sqrt_xi = std::sqrt(xi), sqrt_reff = std::sqrt(r);
      Vec3 v_q;
      double inv_mc = 0.0;
      for (int j = 0; j < 3; ++j) {
        v_q += m.velocity[v[j]] * c.w[j];
        inv_mc += c.w[j] * c.w[j] * m.inv_mass[v[j]];
      }
      const Vec3 v_rel = p.velocity[i] - v_q;
      const ContactParameters& cp = table_.pair(p.material[i], material_);
      const double f_n = Normal::force(cp, sqrt_reff, xi, sqrt_xi, -dot(v_rel, nrm));
      c.f = nrm * f_n;
      c.energy = Normal::elastic_energy(cp, sqrt_reff, xi);
      if constexpr (Tangential::kHasHistory) {
        // The previous spring of this grain nearest to the contact point, if close enough.
        const MembraneState& ms = m;
        const std::uint32_t h0 = history_begin_[i], h1 = history_begin_[i + 1];
        double best = 0.25 * r * r;
        std::uint32_t pick = h1;
        for (std::uint32_t h = h0; h < h1 && h - h0 < 64; ++h) {
          const double d2 = norm2(ms.contact_point[h] - c.point);
          if (!(used >> (h - h0) & 1u) && d2 < best) best = d2, pick = h;
        }
        if (pick < h1) {
          c.spring = ms.contact_spring[pick];
          used |= std::uint64_t{1} << (pick - h0);
        }
        const double l = r - 0.5 * xi;
        const Vec3 v_c = v_rel - cross(p.angular_velocity[i] * l, nrm);
        const Vec3 v_t = v_c - nrm * dot(nrm, v_c);
        const double m_eff = 1.0 / (p.inv_mass[i] + inv_mc);
        const Vec3 f_t =
            Tangential::force(cp, sqrt_reff, sqrt_xi, m_eff, f_n, nrm, v_t, dt, c.spring);
        c.f += f_t;
        c.torque = cross(nrm, f_t) * (-l);
      }
    }
  }

  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  MaterialTable table_;
  int material_;
  double skin_;
  ContactTimeStepPolicy policy_;
  // Derived data, rebuilt from the state (never checkpointed).
  std::vector<std::uint32_t> adjacent_;           // triangle across edge (k, k+1) of t
  std::vector<std::uint32_t> fan_offset_, fan_;   // triangles around each vertex
  std::vector<Vec3> reference_;                   // vertex positions at the last rebuild
  std::vector<std::uint32_t> offset_, triangle_;  // candidates per grain (CSR, ascending t)
  std::vector<Slot> slot_;
  std::vector<std::uint32_t> history_begin_;
  Vec3 total_force_;
  double energy_ = 0.0;
  std::size_t count_ = 0;
};

}  // namespace granbeam
