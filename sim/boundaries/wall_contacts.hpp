#pragma once
// Contacts of particles with rigid walls (planes, cylinders), one template for both geometries
// and every contact law. Each wall keeps a candidate list (particles within R + skin at the last
// rebuild) with tangential history keyed by particle id, and reports the total force on it.
// A wall may also (or only) act on membrane vertices, as frictionless spheres of radius
// vertex_radius; their reaction enters the wall's force, hence the servo's measured load.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "sim/boundaries/wall_geometry.hpp"
#include "sim/contact/contact_history.hpp"
#include "sim/contact/contact_report.hpp"
#include "sim/contact/materials.hpp"
#include "sim/contact/particle_contacts.hpp"
#include "sim/contact/time_scales.hpp"
#include "sim/core/effect.hpp"

namespace granbeam {

template <class Spec, class Normal, class Tangential>
class WallContacts final : public Effect, public ContactReport {
 public:
  WallContacts(std::vector<Spec> specs, MaterialTable table, double skin,
               ContactTimeStepPolicy policy)
      : specs_(std::move(specs)),
        table_(std::move(table)),
        skin_(skin),
        policy_(policy),
        candidates_(specs_.size()),
        buffer_(specs_.size()) {}

  std::string name() const override { return Spec::kFamily; }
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
    for (std::size_t w = 0; w < specs_.size(); ++w) {
      const Spec& sp = specs_[w];
      const auto& wall = walls[w];
      const std::vector<std::uint32_t>& c = candidates_[w];
      Contribution* buf = buffer_[w].data();
      [[maybe_unused]] Vec3* spring =
          Tangential::kHasHistory ? Spec::history(s)[w].spring.data() : nullptr;
      const long long nc = static_cast<long long>(c.size());
#pragma omp parallel for schedule(static)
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
        const double sqrt_xi = std::sqrt(xi), sqrt_reff = std::sqrt(p.radius[i]);
        const Vec3 v_rel = p.velocity[i] - wall.velocity;
        const double f_n = Normal::force(cp, sqrt_reff, xi, sqrt_xi, -dot(v_rel, n));
        Contribution b;
        b.f = n * f_n;
        if constexpr (Tangential::kHasHistory) {
          const double l = p.radius[i] - 0.5 * xi;  // lever arm to the middle of the overlap
          const Vec3 v_c = v_rel - cross(p.angular_velocity[i] * l, n);
          const Vec3 v_t = v_c - n * dot(n, v_c);
          const Vec3 f_t =
              Tangential::force(cp, sqrt_reff, sqrt_xi, p.mass[i], f_n, n, v_t, dt, spring[k]);
          b.f += f_t;
          b.torque = cross(n, f_t) * (-l);
        }
        buf[k] = b;
      }
      // Serial, ordered accumulation: deterministic for any thread count.
      Vec3 total;
      for (long long k = 0; k < nc; ++k) {
        p.force[c[k]] += buf[k].f;
        if constexpr (Tangential::kHasHistory) p.torque[c[k]] += buf[k].torque;
        total -= buf[k].f;
      }
      if (sp.acts_on.membrane) total -= membrane_vertex_forces(sp, wall, s.membrane);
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
        const double t_c = hertz_contact_time(
            m, r_min[a], table_.pair(a, sp.material).effective_modulus, policy_.reference_speed);
        out.push_back({name(),
                       fmt::format("Hertz contact time t_c = {:.4g} s of '{}' on {} at {:.3g} m/s",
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
        const double t_c = hertz_contact_time(
            m_v, r_v, table_.pair(sp.acts_on.membrane_material, sp.material).effective_modulus,
            policy_.reference_speed);
        out.push_back({name(),
                       fmt::format("Hertz contact time t_c = {:.4g} s of membrane vertices on {} "
                                   "at {:.3g} m/s",
                                   t_c, sp.label, policy_.reference_speed),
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
    return b;
  }

 private:
  // Frictionless normal contacts of the membrane vertices (serial, in vertex order); returns
  // the total force on the vertices.
  Vec3 membrane_vertex_forces(const Spec& sp, const typename Spec::WallState& wall,
                              MembraneState& m) const {
    const ContactParameters& cp = table_.pair(sp.acts_on.membrane_material, sp.material);
    const double r_v = sp.acts_on.vertex_radius, sqrt_r = std::sqrt(r_v);
    Vec3 total;
    for (std::size_t v = 0; v < m.size(); ++v) {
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

  struct Contribution {
    Vec3 f, torque;
  };
  std::vector<Spec> specs_;
  MaterialTable table_;
  double skin_;
  ContactTimeStepPolicy policy_;
  std::vector<std::vector<std::uint32_t>> candidates_;
  std::vector<std::vector<Contribution>> buffer_;
};

}  // namespace granbeam
