#pragma once
// Particle-particle contacts: the pair loop, written once as a template over the normal and
// tangential laws. Forces go to per-pair buffers, then an ordered per-particle gather sums them,
// so the result has the same bits for any thread count.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "sim/contact/contact_history.hpp"
#include "sim/contact/materials.hpp"
#include "sim/contact/time_scales.hpp"
#include "sim/core/effect.hpp"

namespace granbeam {

// Time-step policy for contacts: dt_auto = auto_fraction * min(T_R, t_c) (physics.md: 1/50),
// dt_max = limit_fraction * min(T_R, t_c).
struct ContactTimeStepPolicy {
  double reference_speed = 1.0;  // m/s, impact speed for t_c
  double auto_fraction = 0.02;
  double limit_fraction = 0.1;
};

namespace detail {
struct PairForce {
  Vec3 f;
};
struct PairForceTorque {
  Vec3 f, torque_i, torque_j;
};
}  // namespace detail

template <class Normal, class Tangential>
class ParticleContacts final : public Effect {
  using Buffer = std::conditional_t<Tangential::kHasHistory, detail::PairForceTorque,
                                    detail::PairForce>;

 public:
  ParticleContacts(MaterialTable table, ContactTimeStepPolicy policy)
      : table_(std::move(table)), policy_(policy) {}

  std::string name() const override { return "contacts"; }
  bool needs_pair_list() const override { return true; }

  void on_rebuild(State& s, const Workspace& w) override {
    buffer_.assign(w.neighbors.pair_count(), Buffer{});
    if constexpr (Tangential::kHasHistory) {
      const auto& own = w.neighbors.owner();
      const auto& par = w.neighbors.partner();
      std::vector<std::uint64_t> keys(own.size());
      for (std::size_t k = 0; k < own.size(); ++k)
        keys[k] = pair_key(s.particles.id[own[k]], s.particles.id[par[k]]);
      remap_history(s.pair_history, std::move(keys));
    }
  }

  void add_forces(State& s, Workspace& w) override {
    ParticleArrays& p = s.particles;
    const NeighborList& nl = w.neighbors;
    const std::uint32_t* own = nl.owner().data();
    const std::uint32_t* par = nl.partner().data();
    const long long npairs = static_cast<long long>(nl.pair_count());
    const double dt = s.dt;
    Buffer* buf = buffer_.data();
    [[maybe_unused]] Vec3* spring = s.pair_history.spring.data();

#pragma omp parallel for schedule(static)
    for (long long k = 0; k < npairs; ++k) {
      const std::uint32_t i = own[k], j = par[k];
      const Vec3 d = p.position[i] - p.position[j];
      const double rsum = p.radius[i] + p.radius[j];
      const double r2 = norm2(d);
      if (r2 >= rsum * rsum) {
        buf[k] = Buffer{};
        if constexpr (Tangential::kHasHistory) spring[k] = Vec3{};
        continue;
      }
      const double r = std::sqrt(r2);
      const Vec3 n = d * (1.0 / r);  // from j to i
      const double xi = rsum - r;
      const double sqrt_xi = std::sqrt(xi);
      const double sqrt_reff = std::sqrt(p.radius[i] * p.radius[j] / rsum);
      const Vec3 v_ij = p.velocity[i] - p.velocity[j];
      const double xi_dot = -dot(v_ij, n);
      const ContactParameters& cp = table_.pair(p.material[i], p.material[j]);
      const double f_n = Normal::force(cp, sqrt_reff, xi, sqrt_xi, xi_dot);
      Buffer b;
      b.f = n * f_n;
      if constexpr (Tangential::kHasHistory) {
        // Lever arms to the contact point, b_ij = -(R_i - xi/2) n, b_ji = (R_j - xi/2) n.
        const double l_i = p.radius[i] - 0.5 * xi, l_j = p.radius[j] - 0.5 * xi;
        const Vec3 v_c =
            v_ij - cross(p.angular_velocity[i] * l_i + p.angular_velocity[j] * l_j, n);
        const Vec3 v_t = v_c - n * dot(n, v_c);
        const double m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
        const Vec3 f_t =
            Tangential::force(cp, sqrt_reff, sqrt_xi, m_eff, f_n, n, v_t, dt, spring[k]);
        b.f += f_t;
        const Vec3 n_x_ft = cross(n, f_t);
        b.torque_i = n_x_ft * (-l_i);
        b.torque_j = n_x_ft * (-l_j);
      }
      buf[k] = b;
    }

    // Ordered gather: own pairs by partner, then reverse pairs by owner.
    const std::uint32_t* off = nl.offset().data();
    const std::uint32_t* roff = nl.reverse_offset().data();
    const std::uint32_t* rpair = nl.reverse_pair().data();
    const long long n = static_cast<long long>(p.size());
#pragma omp parallel for schedule(static)
    for (long long i = 0; i < n; ++i) {
      Vec3 f, t;
      for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
        f += buf[k].f;
        if constexpr (Tangential::kHasHistory) t += buf[k].torque_i;
      }
      for (std::uint32_t m = roff[i]; m < roff[i + 1]; ++m) {
        const std::uint32_t k = rpair[m];
        f -= buf[k].f;
        if constexpr (Tangential::kHasHistory) t += buf[k].torque_j;
      }
      p.force[i] += f;
      if constexpr (Tangential::kHasHistory) p.torque[i] += t;
    }
  }

  std::vector<StabilityLimit> stability_limits(const State& s) const override {
    // Smallest radius per particle material bounds both T_R and t_c.
    const ParticleArrays& p = s.particles;
    std::vector<double> r_min(table_.size(), std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < p.size(); ++i)
      r_min[p.material[i]] = std::min(r_min[p.material[i]], p.radius[i]);
    double t_min = std::numeric_limits<double>::infinity();
    std::string why;
    for (int a = 0; a < table_.size(); ++a) {
      if (!std::isfinite(r_min[a])) continue;
      const Material& m = table_.material(a);
      const double t_r = rayleigh_time(r_min[a], m);
      if (t_r < t_min) {
        t_min = t_r;
        why = fmt::format("Rayleigh time T_R = {:.4g} s of material '{}' at R = {:.4g} m", t_r,
                          m.name, r_min[a]);
      }
      for (int b = a; b < table_.size(); ++b) {
        if (!std::isfinite(r_min[b])) continue;
        const double ma = table_.material(a).density * 4.0 / 3.0 * std::numbers::pi *
                          std::pow(r_min[a], 3);
        const double mb = table_.material(b).density * 4.0 / 3.0 * std::numbers::pi *
                          std::pow(r_min[b], 3);
        const double t_c = hertz_contact_time(ma * mb / (ma + mb),
                                              r_min[a] * r_min[b] / (r_min[a] + r_min[b]),
                                              table_.pair(a, b).effective_modulus,
                                              policy_.reference_speed);
        if (t_c < t_min) {
          t_min = t_c;
          why = fmt::format("Hertz contact time t_c = {:.4g} s of '{}'-'{}' at {:.3g} m/s", t_c,
                            m.name, table_.material(b).name, policy_.reference_speed);
        }
      }
    }
    if (!std::isfinite(t_min)) return {};
    return {StabilityLimit{name(), why, policy_.limit_fraction * t_min,
                           policy_.auto_fraction * t_min}};
  }

  double potential_energy(const State& s, const Workspace& w) const override {
    const ParticleArrays& p = s.particles;
    double e = 0.0;
    for (std::size_t k = 0; k < w.neighbors.pair_count(); ++k) {
      const std::uint32_t i = w.neighbors.owner()[k], j = w.neighbors.partner()[k];
      const double rsum = p.radius[i] + p.radius[j];
      const double xi = rsum - norm(p.position[i] - p.position[j]);
      if (xi > 0.0)
        e += Normal::elastic_energy(table_.pair(p.material[i], p.material[j]),
                                    std::sqrt(p.radius[i] * p.radius[j] / rsum), xi);
    }
    return e;
  }

  std::size_t allocated_bytes(const State& s) const override {
    return buffer_.capacity() * sizeof(Buffer) + s.pair_history.bytes();
  }

  const MaterialTable& materials() const { return table_; }

 private:
  MaterialTable table_;
  ContactTimeStepPolicy policy_;
  std::vector<Buffer> buffer_;
};

}  // namespace granbeam
