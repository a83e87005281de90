#pragma once
// Contacts of particles with rigid walls (planes, cylinders), one template for both geometries
// and every contact law. Each wall keeps a candidate list (particles within R + skin at the last
// rebuild) with tangential history keyed by particle id, and reports the total force on it.
// A wall may also (or only) act on membrane vertices, as frictionless spheres of radius
// vertex_radius; their reaction enters the wall's force, hence the servo's measured load. The
// vertices within reach keep a candidate list of their own, rebuilt when the vertices and the
// walls have moved far enough (vertex_stale()), not at the grains' neighbour rebuilds.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "sim/boundaries/wall_geometry.hpp"
#include "sim/contact/contact_history.hpp"
#include "sim/contact/contact_point.hpp"
#include "sim/contact/contact_report.hpp"
#include "sim/contact/law_traits.hpp"
#include "sim/contact/materials.hpp"
#include "sim/contact/particle_contacts.hpp"
#include "sim/contact/time_scales.hpp"
#include "sim/engine/effect.hpp"
#include "sim/neighbors/neighbor_list.hpp"

namespace granbeam {

template <class Spec, class Normal, class Tangential>
class WallContacts final : public Effect, public ContactReport {
  // Planes have an explicitly vectorised kernel (plane_vector) for a normal law with a lane form.
  static constexpr bool kVectorPlane = std::is_same_v<Spec, PlaneSpec> && kHasLanes<Normal>;
  struct Contribution {
    Vec3 f, torque;
  };
  static_assert(sizeof(Contribution) == 6 * sizeof(double), "plane_vector stores Vec3 pairs");

 public:
  WallContacts(std::vector<Spec> specs, MaterialTable table, double skin,
               ContactTimeStepPolicy policy)
      : specs_(std::move(specs)),
        table_(std::move(table)),
        skin_(skin),
        policy_(policy),
        candidates_(specs_.size()),
        buffer_(specs_.size()),
        candidate_material_(specs_.size(), -1) {
    for (const Spec& sp : specs_) on_membrane_ |= sp.acts_on.membrane;
    if (on_membrane_) vertex_candidates_.resize(specs_.size());
  }

  std::string name() const override { return Spec::kFamily; }
  // Rebuilds of the membrane vertex candidates so far (own and at neighbour rebuilds); for tests.
  std::size_t vertex_rebuild_count() const { return vertex_rebuilds_; }
  const std::vector<Spec>& specs() const { return specs_; }

  void advance(State& s, double dt) override {
    auto& walls = Spec::walls(s);
    for (std::size_t w = 0; w < specs_.size(); ++w) {
      if constexpr (std::is_same_v<Spec, PlaneSpec>) {
        const PlaneSpec& sp = specs_[w];
        if (sp.motion == WallMotion::Servo) {
          // Proportional servo on the normal load measured at the previous step.
          const double load = -dot(walls[w].force, walls[w].normal);
          const double speed = std::clamp(sp.servo_gain * (sp.servo_target_force - load),
                                          -sp.servo_max_speed, sp.servo_max_speed);
          walls[w].velocity = walls[w].normal * speed;
        }
      }
      if constexpr (std::is_same_v<Spec, CylinderSpec>) {
        // During a velocity ramp the wall covers exactly the ramp's distance over the step
        // (s.time is already the step's end), so its path does not depend on dt.
        const CylinderSpec& sp = specs_[w];
        const double t1 = s.time, t0 = t1 - dt;
        if (sp.ramp_time > 0.0 && t0 < sp.ramp_start + sp.ramp_time) {
          const double a = (t0 - sp.ramp_start) / sp.ramp_time,
                       b = (t1 - sp.ramp_start) / sp.ramp_time;
          const Vec3 step =
              sp.ramp_velocity *
              (sp.ramp_time * (velocity_ramp_distance(b) - velocity_ramp_distance(a)));
          walls[w].velocity = sp.ramp_velocity * velocity_ramp_fraction(b);
          walls[w].point += step;
          walls[w].travel += step;
          continue;
        }
        // A velocity change a stage started (CylinderState::change), the same way: the distance
        // of the step at the old velocity plus the ramp's share of the difference.
        if (const VelocityChange& c = walls[w].change; c.active_at(t0)) {
          const double a = (t0 - c.start) / c.duration, b = (t1 - c.start) / c.duration;
          const Vec3 dv = c.to - c.from;
          const Vec3 step =
              c.from * dt +
              dv * (c.duration * (velocity_ramp_distance(b) - velocity_ramp_distance(a)));
          walls[w].velocity = b >= 1.0 ? c.to : c.from + dv * velocity_ramp_fraction(b);
          walls[w].point += step;
          walls[w].travel += step;
          continue;
        }
      }
      const Vec3 step = walls[w].velocity * dt;
      walls[w].point += step;
      walls[w].travel += step;
    }
  }

  double boundary_travel(const State& s) const override {
    double t = 0.0;
    for (const auto& w : Spec::walls(s)) t = std::max(t, norm(w.travel));
    return t;
  }

  void on_rebuild(State& s, const Workspace&) override {
    if (on_membrane_) rebuild_vertex_candidates(s);
    const ParticleArrays& p = s.particles;
    auto& walls = Spec::walls(s);
    for (std::size_t w = 0; w < specs_.size(); ++w) {
      walls[w].travel = Vec3{};
      std::vector<std::uint32_t>& c = candidates_[w];
      c.clear();
      Vec3 n;
      const std::size_t np = specs_[w].acts_on.particles ? p.size() : 0;
      for (std::size_t i = 0; i < np; ++i)
        if (specs_[w].overlap(walls[w], p.position[i], p.radius[i], n) > -skin_)
          c.push_back(static_cast<std::uint32_t>(i));
      buffer_[w].assign(c.size(), Contribution{});
      // The material of every candidate when they share one (the vector kernel's case), else -1.
      candidate_material_[w] = c.empty() ? -1 : p.material[c[0]];
      for (std::uint32_t i : c)
        if (p.material[i] != candidate_material_[w]) candidate_material_[w] = -1;
      if constexpr (Tangential::kHasHistory) {
        std::vector<std::uint64_t> keys(c.size());
        for (std::size_t k = 0; k < c.size(); ++k) keys[k] = p.id[c[k]];
        remap_history(Spec::history(s)[w], std::move(keys));
      }
    }
  }

  void add_forces(State& s, Workspace&) override {
    ParticleArrays& p = s.particles;
    auto& walls = Spec::walls(s);
    const double dt = s.dt;
    // One parallel region for all walls (their loops share out without waiting for each other),
    // then the serial, ordered accumulation wall by wall.
#pragma omp parallel
    for (std::size_t w = 0; w < specs_.size(); ++w) {
      const Spec& sp = specs_[w];
      const auto& wall = walls[w];
      const std::vector<std::uint32_t>& c = candidates_[w];
      Contribution* buf = buffer_[w].data();
      [[maybe_unused]] Vec3* spring =
          Tangential::kHasHistory ? Spec::history(s)[w].spring.data() : nullptr;
      const long long nc = static_cast<long long>(c.size());
      bool vec = false;
      if constexpr (kVectorPlane)
        vec = policy_.kernel == ContactKernel::Vectorized && candidate_material_[w] >= 0;
      if (vec) {
        if constexpr (kVectorPlane)
          plane_vector(s, sp, wall, c, buf, spring,
                       table_.pair(candidate_material_[w], sp.material));
      } else {
#pragma omp for schedule(static) nowait
        for (long long k = 0; k < nc; ++k) {
          const std::uint32_t i = c[k];
          Vec3 n;
          const double xi = sp.overlap(wall, p.position[i], p.radius[i], n);
          if (xi <= 0.0) {
            buf[k] = Contribution{};
            if constexpr (Tangential::kHasHistory) spring[k] = Vec3{};
            continue;
          }
          const ContactParameters& cp = table_.pair(p.material[i], sp.material);
          // A rigid wall has infinite radius and mass: R_eff = R_i, m_eff = m_i.
          ContactPoint cpt;
          cpt.n = n;
          cpt.xi = xi;
          cpt.sqrt_xi = std::sqrt(xi), cpt.sqrt_reff = std::sqrt(p.radius[i]);
          cpt.v_rel = p.velocity[i] - wall.velocity;
          // The lever arm to the middle of the overlap.
          [[maybe_unused]] const double l = p.radius[i] - 0.5 * xi;
          Vec3 no_spring;
          if constexpr (Tangential::kHasHistory)
            cpt.spin = p.angular_velocity[i] * l, cpt.m_eff = p.mass[i];
          const ContactForce cf = contact_force<Normal, Tangential, PlainArithmetic>(
              cp, cpt, dt, Tangential::kHasHistory ? spring[k] : no_spring);
          Contribution b;
          b.f = cf.f;
          if constexpr (Tangential::kHasHistory) b.torque = cf.n_x_ft * (-l);
          buf[k] = b;
        }
      }
    }
    if (on_membrane_ && vertex_stale(s)) rebuild_vertex_candidates(s);
    for (std::size_t w = 0; w < specs_.size(); ++w) {
      const Spec& sp = specs_[w];
      const auto& wall = walls[w];
      const std::vector<std::uint32_t>& c = candidates_[w];
      const Contribution* buf = buffer_[w].data();
      const long long nc = static_cast<long long>(c.size());
      // Serial, ordered accumulation: deterministic for any thread count.
      Vec3 total;
      for (long long k = 0; k < nc; ++k) {
        p.force[c[k]] += buf[k].f;
        if constexpr (Tangential::kHasHistory) p.torque[c[k]] += buf[k].torque;
        total -= buf[k].f;
      }
      if (sp.acts_on.membrane)
        total -= membrane_vertex_forces(sp, wall, vertex_candidates_[w], s.membrane);
      walls[w].force = total;
    }
  }

  std::vector<StabilityLimit> stability_limits(const State& s) const override {
    const ParticleArrays& p = s.particles;
    std::vector<double> r_min(table_.size(), std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < p.size(); ++i)
      r_min[p.material[i]] = std::min(r_min[p.material[i]], p.radius[i]);
    std::vector<StabilityLimit> out;
    for (const Spec& sp : specs_) {
      for (int a = 0; a < table_.size(); ++a) {
        if (!std::isfinite(r_min[a]) || !sp.acts_on.particles) continue;
        const double m =
            table_.material(a).density * 4.0 / 3.0 * std::numbers::pi * std::pow(r_min[a], 3);
        const double t_c = Normal::contact_time(
            m, r_min[a], table_.pair(a, sp.material).effective_modulus, policy_.reference_speed);
        out.push_back(
            {name(),
             fmt::format("{} t_c = {:.4g} s of '{}' on {} at {:.3g} m/s", Normal::kContactTimeName,
                         t_c, table_.material(a).name, sp.label, policy_.reference_speed),
             policy_.limit_fraction * t_c, policy_.auto_fraction * t_c});
      }
      if (sp.acts_on.membrane) {
        const MembraneState& m = s.membrane;
        double m_v = std::numeric_limits<double>::infinity();
        for (std::size_t v = 0; v < m.size(); ++v)
          if (!m.fixed[v]) m_v = std::min(m_v, m.mass[v]);
        if (!std::isfinite(m_v)) continue;
        const double r_v = sp.acts_on.vertex_radius;
        const double t_c = Normal::contact_time(
            m_v, r_v, table_.pair(sp.acts_on.membrane_material, sp.material).effective_modulus,
            policy_.reference_speed);
        out.push_back(
            {name(),
             fmt::format("{} t_c = {:.4g} s of membrane vertices on {} "
                         "at {:.3g} m/s",
                         Normal::kContactTimeName, t_c, sp.label, policy_.reference_speed),
             policy_.limit_fraction * t_c, policy_.auto_fraction * t_c});
      }
    }
    return out;
  }

  double potential_energy(const State& s, const Workspace&) const override {
    const ParticleArrays& p = s.particles;
    const auto& walls = Spec::walls(s);
    double e = 0.0;
    for (std::size_t w = 0; w < specs_.size(); ++w) {
      for (std::uint32_t i : candidates_[w]) {
        Vec3 n;
        const double xi = specs_[w].overlap(walls[w], p.position[i], p.radius[i], n);
        if (xi > 0.0)
          e += Normal::elastic_energy(table_.pair(p.material[i], specs_[w].material),
                                      std::sqrt(p.radius[i]), xi);
      }
      const Spec& sp = specs_[w];
      if (!sp.acts_on.membrane) continue;
      const ContactParameters& cp = table_.pair(sp.acts_on.membrane_material, sp.material);
      for (const Vec3& x : s.membrane.position) {
        Vec3 n;
        const double xi = sp.overlap(walls[w], x, sp.acts_on.vertex_radius, n);
        if (xi > 0.0) e += Normal::elastic_energy(cp, std::sqrt(sp.acts_on.vertex_radius), xi);
      }
    }
    return e;
  }

  std::vector<Observable> observables(const State& s) const override {
    std::vector<Observable> out;
    const auto& walls = Spec::walls(s);
    for (std::size_t w = 0; w < specs_.size(); ++w) {
      const auto& st = walls[w];
      out.push_back({fmt::format("walls/{}/force", specs_[w].label),
                     "N",
                     {st.force.x, st.force.y, st.force.z}});
      out.push_back({fmt::format("walls/{}/position", specs_[w].label),
                     "m",
                     {st.point.x, st.point.y, st.point.z}});
    }
    return out;
  }

  // Grain contacts of the last force evaluation: the contact point lies (R_i - xi) from the
  // centre along -n, so f . (x_c - x_i) = -(R_i - xi) f . n. Membrane vertices are not grains.
  double love_weber_trace(const State& s) const override {
    const ParticleArrays& p = s.particles;
    const auto& walls = Spec::walls(s);
    double t = 0.0;
    for (std::size_t w = 0; w < specs_.size(); ++w) {
      const std::vector<std::uint32_t>& c = candidates_[w];
      if (buffer_[w].size() != c.size()) continue;
      for (std::size_t k = 0; k < c.size(); ++k) {
        const std::uint32_t i = c[k];
        Vec3 n;
        const double xi = specs_[w].overlap(walls[w], p.position[i], p.radius[i], n);
        if (xi > 0.0) t -= (p.radius[i] - xi) * dot(buffer_[w][k].f, n);
      }
    }
    return t;
  }

  std::size_t allocated_bytes(const State& s) const override {
    std::size_t b = 0;
    for (std::size_t w = 0; w < specs_.size(); ++w) {
      b += candidates_[w].capacity() * sizeof(std::uint32_t) +
           buffer_[w].capacity() * sizeof(Contribution);
      if constexpr (Tangential::kHasHistory) b += Spec::history(s)[w].bytes();
    }
    return b + vertex_candidate_bytes();
  }

  // What the membrane-vertex candidates hold (0 when no wall acts on the membrane).
  std::size_t vertex_candidate_bytes() const {
    std::size_t b = (vertex_reference_.capacity() + wall_reference_.capacity()) * sizeof(Vec3);
    for (const auto& c : vertex_candidates_) b += c.capacity() * sizeof(std::uint32_t);
    return b;
  }

 private:
  // The candidates of one plane, kW at a time (an orphaned `omp for nowait`): the same IEEE
  // operations, in the same order, as the scalar loop of add_forces (the laws' force_lanes
  // mirror their force), so every lane has its bits
  // (tests/validation/test_vectorized_kernel.cpp). The last group repeats its last candidate in the
  // unused lanes, which store the same results twice.
  template <class S = Spec>
  void plane_vector(State& s, const Spec& sp, const typename S::WallState& wall,
                    const std::vector<std::uint32_t>& c, Contribution* buf,
                    [[maybe_unused]] Vec3* spring, const ContactParameters& cp) {
    using V = simd::Vd;
    constexpr int kW = V::kWidth;
    (void)sp;
    const ParticleArrays& p = s.particles;
    const long long nc = static_cast<long long>(c.size());
    const long long groups = (nc + kW - 1) / kW;
    const double dt = s.dt;
#pragma omp for schedule(static) nowait
    for (long long q = 0; q < groups; ++q) {
      std::uint32_t ks[kW], is[kW];
      const long long k0 = q * kW;
      const long long last = std::min<long long>(nc, k0 + kW) - 1;
      for (int l = 0; l < kW; ++l) {
        ks[l] = static_cast<std::uint32_t>(std::min<long long>(k0 + l, last));
        is[l] = c[ks[l]];
      }
      std::uint32_t kf[kW], kt[kW];  // buf[k].f and buf[k].torque as Vec3 indices
      for (int l = 0; l < kW; ++l) kf[l] = 2 * ks[l], kt[l] = 2 * ks[l] + 1;
      const V zero(0.0);
      const V nx(wall.normal.x), ny(wall.normal.y), nz(wall.normal.z);
      V x, y, z;
      simd::load_vec3s(&p.position.data()->x, is, x, y, z);
      const V r = V::gather(p.radius.data(), is);
      const V xi = r - ((x - V(wall.point.x)) * nx + (y - V(wall.point.y)) * ny +
                        (z - V(wall.point.z)) * nz);
      const auto touch = simd::not_le(xi, zero);
      double* out = &buf->f.x;
      if (simd::none(touch)) {
        simd::store_vec3s(out, kf, zero, zero, zero);
        if constexpr (Tangential::kHasHistory) {
          simd::store_vec3s(out, kt, zero, zero, zero);
          simd::store_vec3s(&spring->x, ks, zero, zero, zero);
        }
        continue;
      }
      ContactLanes<V> pt;
      pt.n = {nx, ny, nz};
      pt.xi = xi;
      pt.sqrt_xi = simd::sqrt(xi), pt.sqrt_reff = simd::sqrt(r);
      V vx, vy, vz;
      simd::load_vec3s(&p.velocity.data()->x, is, vx, vy, vz);
      pt.v_rel = {vx - V(wall.velocity.x), vy - V(wall.velocity.y), vz - V(wall.velocity.z)};
      Lanes3<V> spr;
      [[maybe_unused]] V l;
      if constexpr (Tangential::kHasHistory) {
        l = r - V(0.5) * xi;
        V wx, wy, wz;
        simd::load_vec3s(&p.angular_velocity.data()->x, is, wx, wy, wz);
        pt.spin = {wx * l, wy * l, wz * l};
        pt.m_eff = V::gather(p.mass.data(), is);
        simd::load_vec3s(&spring->x, ks, spr.x, spr.y, spr.z);
      }
      const ContactForceLanes<V> cf =
          contact_force_lanes<Normal, Tangential, PlainArithmetic>(cp, pt, V(dt), spr);
      const V fx = cf.f.x, fy = cf.f.y, fz = cf.f.z;
      if constexpr (Tangential::kHasHistory) {
        simd::store_vec3s(&spring->x, ks, simd::select(touch, spr.x, zero),
                          simd::select(touch, spr.y, zero), simd::select(touch, spr.z, zero));
        const V ml = -l;
        const V tx = cf.n_x_ft.x * ml, ty = cf.n_x_ft.y * ml, tz = cf.n_x_ft.z * ml;
        simd::store_vec3s(out, kt, simd::select(touch, tx, zero), simd::select(touch, ty, zero),
                          simd::select(touch, tz, zero));
      }
      simd::store_vec3s(out, kf, simd::select(touch, fx, zero), simd::select(touch, fy, zero),
                        simd::select(touch, fz, zero));
    }
  }

  // Whether a vertex that is no candidate of a wall may now touch it: the overlap of a vertex
  // with a translating plane or cylinder changes by at most the vertex's displacement plus the
  // wall's, and the non-candidates were at least vertex_skin() away at the rebuild.
  bool vertex_stale(const State& s) const {
    const auto& walls = Spec::walls(s);
    if (wall_reference_.size() != walls.size()) return true;
    double wall_motion = 0.0;
    for (std::size_t w = 0; w < walls.size(); ++w)
      wall_motion = std::max(wall_motion, norm(walls[w].point - wall_reference_[w]));
    return !(max_displacement_since(s.membrane.position, vertex_reference_) + wall_motion <
             0.5 * vertex_skin());
  }
  // The grains' skin: a rebuild is one pass over the vertices per wall (what every step cost
  // before the candidate lists), needed once per half skin of motion.
  double vertex_skin() const {
    return skin_;
  }

  void rebuild_vertex_candidates(const State& s) {
    const MembraneState& m = s.membrane;
    const auto& walls = Spec::walls(s);
    ++vertex_rebuilds_;
    vertex_reference_ = m.position;
    wall_reference_.resize(walls.size());
    for (std::size_t w = 0; w < walls.size(); ++w) wall_reference_[w] = walls[w].point;
    for (std::size_t w = 0; w < specs_.size(); ++w) {
      std::vector<std::uint32_t>& c = vertex_candidates_[w];
      c.clear();
      if (!specs_[w].acts_on.membrane) continue;
      const double r_v = specs_[w].acts_on.vertex_radius;
      Vec3 n;
      for (std::size_t v = 0; v < m.size(); ++v)
        if (specs_[w].overlap(walls[w], m.position[v], r_v, n) > -vertex_skin())
          c.push_back(static_cast<std::uint32_t>(v));
    }
  }

  // Frictionless normal contacts of the membrane vertices (serial, in vertex order: the
  // candidates ascend, and a vertex that is none does not touch); returns the total force on
  // the vertices.
  Vec3 membrane_vertex_forces(const Spec& sp, const typename Spec::WallState& wall,
                              const std::vector<std::uint32_t>& candidates,
                              MembraneState& m) const {
    const ContactParameters& cp = table_.pair(sp.acts_on.membrane_material, sp.material);
    const double r_v = sp.acts_on.vertex_radius, sqrt_r = std::sqrt(r_v);
    Vec3 total;
    for (const std::uint32_t v : candidates) {
      Vec3 n;
      const double xi = sp.overlap(wall, m.position[v], r_v, n);
      if (xi <= 0.0) continue;
      const double f_n =
          Normal::force(cp, sqrt_r, xi, std::sqrt(xi), -dot(m.velocity[v] - wall.velocity, n));
      m.force[v] += n * f_n;
      total += n * f_n;
    }
    return total;
  }

  std::vector<Spec> specs_;
  MaterialTable table_;
  double skin_;
  ContactTimeStepPolicy policy_;
  std::vector<std::vector<std::uint32_t>> candidates_;
  std::vector<std::vector<Contribution>> buffer_;
  std::vector<int> candidate_material_;  // per wall: the candidates' common material, or -1
  // Membrane vertices (only when a wall acts on them): per wall the vertices within
  // vertex_skin() at the last vertex rebuild, and the vertex and wall positions then.
  bool on_membrane_ = false;
  std::vector<std::vector<std::uint32_t>> vertex_candidates_;
  std::vector<Vec3> vertex_reference_, wall_reference_;
  std::size_t vertex_rebuilds_ = 0;
};

}  // namespace granbeam
