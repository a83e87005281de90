#pragma once
// Particle-particle contacts: the pair loop, written once as a template over the normal and
// tangential laws. Forces go to per-pair buffers, then an ordered per-particle gather sums them,
// so the result has the same bits for any thread count.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>

#include <omp.h>

#include <fmt/format.h>

#include "sim/contact/contact_history.hpp"
#include "sim/contact/contact_report.hpp"
#include "sim/contact/hertz_brilliantov_normal.hpp"
#include "sim/contact/materials.hpp"
#include "sim/contact/simd.hpp"
#include "sim/contact/time_scales.hpp"
#include "sim/core/effect.hpp"

namespace granbeam {

// Which implementation of the pair loop runs (`effects.contacts.kernel`).
enum class ContactKernel { Vectorized, Scalar };

// Time-step policy for contacts: dt_auto = auto_fraction * min(T_R, t_c) (physics.md: 1/50),
// dt_max = limit_fraction * min(T_R, t_c); plus the pair-loop options.
struct ContactTimeStepPolicy {
  double reference_speed = 1.0;  // m/s, impact speed for t_c
  double auto_fraction = 0.02;
  double limit_fraction = 0.1;
  ContactKernel kernel = ContactKernel::Vectorized;
  bool radii_fixed = true;  // no radius growth: per-pair sqrt(R_eff) and m_eff are cached
};

// Per-pair results as rows of 4 doubles, so the gather reads each contribution with one
// 32-byte load: `fj` holds [f 0 | torque_j 0] per pair (what the reverse gather, which jumps
// around memory, needs: one cache line), `ti` holds [torque_i 0] per pair (read in order).
// f is the force on the owner i; the partner j gets -f. Frictionless laws store f only.
struct PairBuffers {
  std::vector<double> fj, ti;
  std::size_t stride = 4;  // doubles per pair in fj: 4 (force) or 8 (force, torque_j)
  void resize(std::size_t n, bool torques) {
    stride = torques ? 8 : 4;
    fj.assign(stride * n + 8, 0.0);
    ti.assign(torques ? 4 * n + 4 : 0, 0.0);
  }
  std::size_t bytes() const { return (fj.capacity() + ti.capacity()) * sizeof(double); }
};

template <class Normal, class Tangential>
class ParticleContacts final : public Effect, public ContactReport {
  static constexpr bool kT = Tangential::kHasHistory;
  // The explicitly vectorised kernel implements exactly the Hertz-Brilliantov normal law.
  static constexpr bool kHasVectorKernel = std::is_same_v<Normal, HertzBrilliantovNormal>;

 public:
  ParticleContacts(MaterialTable table, ContactTimeStepPolicy policy)
      : table_(std::move(table)), policy_(policy) {}

  std::string name() const override { return "contacts"; }
  bool needs_pair_list() const override { return true; }

  void on_rebuild(State& s, const Workspace& w) override {
    const std::size_t npairs = w.neighbors.pair_count();
    buffer_.resize(npairs, kT);
    evaluated_ = nullptr;  // until the next force evaluation
    recorded_ = false;
    const ParticleArrays& p = s.particles;
    uniform_material_ = true;
    for (std::size_t i = 1; i < p.size(); ++i) uniform_material_ &= p.material[i] == p.material[0];
    if (policy_.radii_fixed) {
      // Pure functions of the two radii and masses, computed exactly as in pair_scalar.
      pair_sqrt_reff_.resize(npairs);
      pair_m_eff_.resize(npairs);
      for (std::size_t k = 0; k < npairs; ++k) {
        const std::uint32_t i = w.neighbors.owner()[k], j = w.neighbors.partner()[k];
        pair_sqrt_reff_[k] = std::sqrt(p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]));
        pair_m_eff_[k] = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
      }
    }
    if constexpr (kT) {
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
    const long long npairs = static_cast<long long>(nl.pair_count());
    recorded_ = recording_;
    evaluated_ = &nl;
    if (recording_) {
      // The reference path (same bits as the vector kernel), keeping F_n,cap and |F_t| per pair.
      record_cap_.assign(static_cast<std::size_t>(npairs),
                         std::numeric_limits<double>::quiet_NaN());
      record_ft_.assign(static_cast<std::size_t>(npairs), 0.0);
    }
    if constexpr (kHasVectorKernel) {
      if (policy_.kernel == ContactKernel::Vectorized && uniform_material_ && p.size() > 0 &&
          !recording_) {
        resize_rows(p.size());
        compacted_.resize(static_cast<std::size_t>(omp_get_max_threads()));
        // One parallel region for the whole pair loop: pack rows, then each thread takes a fixed
        // slice of the pair list: pairs out of contact get zero rows (and springs) at once; those
        // in contact are compacted and run through the vector kernel four at a time; then the
        // ordered gather. Every pair's result is a pure function of its own inputs, so the
        // grouping into lanes cannot change any bit.
#pragma omp parallel
        {
          const int nt = omp_get_num_threads(), t = omp_get_thread_num();
          pack_rows(p);  // orphaned `omp for`, ends with a barrier
          std::vector<std::uint32_t>& list = compacted_[static_cast<std::size_t>(t)];
          const long long lo = npairs * t / nt, hi = npairs * (t + 1) / nt;
          filter_contacts(s, nl, lo, hi, list);
          if (!list.empty()) {
            while (list.size() % 4) list.push_back(list.back());  // repeat a lane: same result
            for (std::size_t q = 0; q < list.size(); q += 4) {
              if (policy_.radii_fixed)
                contacts4<true>(s, nl, &list[q]);
              else
                contacts4<false>(s, nl, &list[q]);
            }
          }
#pragma omp barrier
          gather(p, nl);  // orphaned `omp for`
        }
        return;
      }
    }
#pragma omp parallel
    {
#pragma omp for schedule(static)
      for (long long k = 0; k < npairs; ++k) pair_scalar(s, nl, k);
      gather(p, nl);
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
        const double ma =
            table_.material(a).density * 4.0 / 3.0 * std::numbers::pi * std::pow(r_min[a], 3);
        const double mb =
            table_.material(b).density * 4.0 / 3.0 * std::numbers::pi * std::pow(r_min[b], 3);
        const double t_c =
            hertz_contact_time(ma * mb / (ma + mb), r_min[a] * r_min[b] / (r_min[a] + r_min[b]),
                               table_.pair(a, b).effective_modulus, policy_.reference_speed);
        if (t_c < t_min) {
          t_min = t_c;
          why = fmt::format("Hertz contact time t_c = {:.4g} s of '{}'-'{}' at {:.3g} m/s", t_c,
                            m.name, table_.material(b).name, policy_.reference_speed);
        }
      }
    }
    if (!std::isfinite(t_min)) return {};
    return {
        StabilityLimit{name(), why, policy_.limit_fraction * t_min, policy_.auto_fraction * t_min}};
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
    return buffer_.bytes() + s.pair_history.bytes() +
           (rows_x_.capacity() + rows_v_.capacity() + rows_w_.capacity()) * sizeof(double);
  }

  const MaterialTable& materials() const {
    return table_;
  }

  double love_weber_trace(const State& s) const override {
    // f_i . (x_c - x_i) + f_j . (x_c - x_j) = -f_i . (x_i - x_j) for f_j = -f_i.
    if (!evaluated_) return 0.0;
    const ParticleArrays& p = s.particles;
    const std::uint32_t* own = evaluated_->owner().data();
    const std::uint32_t* par = evaluated_->partner().data();
    double t = 0.0;
    for (std::size_t k = 0; k < evaluated_->pair_count(); ++k) {
      const double* f = &buffer_.fj[buffer_.stride * k];
      const Vec3 d = p.position[own[k]] - p.position[par[k]];
      t -= f[0] * d.x + f[1] * d.y + f[2] * d.z;
    }
    return t;
  }
  void set_recording(bool on) override {
    recording_ = on;
  }
  bool recorded() const override {
    return recorded_;
  }
  void grain_pairs(const State& s, std::vector<GrainPairRecord>& out) const override {
    out.clear();
    if (!recorded_ || !evaluated_) return;
    const ParticleArrays& p = s.particles;
    for (std::size_t k = 0; k < evaluated_->pair_count(); ++k) {
      if (std::isnan(record_cap_[k])) continue;  // not touching
      const double* f = &buffer_.fj[buffer_.stride * k];
      const std::uint32_t i = evaluated_->owner()[k], j = evaluated_->partner()[k];
      out.push_back({i, j, Vec3{f[0], f[1], f[2]}, record_cap_[k], record_ft_[k],
                     table_.pair(p.material[i], p.material[j]).friction});
    }
  }

 private:
  // Reference implementation: one pair, plain scalar code (physics.md formulas).
  void pair_scalar(State& s, const NeighborList& nl, long long k) {
    const ParticleArrays& p = s.particles;
    const std::uint32_t i = nl.owner()[k], j = nl.partner()[k];
    PairBuffers& out = buffer_;
    auto store = [&](const Vec3& f, const Vec3& ti, const Vec3& tj) {
      double* row = &out.fj[out.stride * k];
      row[0] = f.x, row[1] = f.y, row[2] = f.z, row[3] = 0.0;
      if constexpr (kT) {
        row[4] = tj.x, row[5] = tj.y, row[6] = tj.z, row[7] = 0.0;
        double* t = &out.ti[4 * k];
        t[0] = ti.x, t[1] = ti.y, t[2] = ti.z, t[3] = 0.0;
      }
    };
    const Vec3 d = p.position[i] - p.position[j];
    const double rsum = p.radius[i] + p.radius[j];
    const double r2 = norm2(d);
    if (r2 >= rsum * rsum) {
      store({}, {}, {});
      if constexpr (kT) s.pair_history.spring[k] = Vec3{};
      return;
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
    if (recording_) record_cap_[k] = f_n;
    Vec3 f = n * f_n, ti, tj;
    if constexpr (kT) {
      // Lever arms to the contact point, b_ij = -(R_i - xi/2) n, b_ji = (R_j - xi/2) n.
      const double l_i = p.radius[i] - 0.5 * xi, l_j = p.radius[j] - 0.5 * xi;
      const Vec3 v_c = v_ij - cross(p.angular_velocity[i] * l_i + p.angular_velocity[j] * l_j, n);
      const Vec3 v_t = v_c - n * dot(n, v_c);
      const double m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
      const Vec3 f_t = Tangential::force(cp, sqrt_reff, sqrt_xi, m_eff, f_n, n, v_t, s.dt,
                                         s.pair_history.spring[k]);
      if (recording_) record_ft_[k] = norm(f_t);
      f += f_t;
      const Vec3 n_x_ft = cross(n, f_t);
      ti = n_x_ft * (-l_i);
      tj = n_x_ft * (-l_j);
    }
    store(f, ti, tj);
  }

  // Particle rows [x y z R], [vx vy vz m], [wx wy wz 0]: one 4-wide load per particle.
  void resize_rows(std::size_t n) {
    rows_x_.resize(4 * n);
    rows_v_.resize(4 * n);
    if constexpr (kT) rows_w_.resize(4 * n);
  }
  // Called inside a parallel region: the loop is shared among its threads.
  void pack_rows(const ParticleArrays& p) {
    const long long n = static_cast<long long>(p.size());
#pragma omp for schedule(static)
    for (long long i = 0; i < n; ++i) {
      double* x = &rows_x_[4 * i];
      x[0] = p.position[i].x, x[1] = p.position[i].y, x[2] = p.position[i].z, x[3] = p.radius[i];
      double* v = &rows_v_[4 * i];
      v[0] = p.velocity[i].x, v[1] = p.velocity[i].y, v[2] = p.velocity[i].z, v[3] = p.mass[i];
      if constexpr (kT) {
        double* w = &rows_w_[4 * i];
        w[0] = p.angular_velocity[i].x, w[1] = p.angular_velocity[i].y;
        w[2] = p.angular_velocity[i].z, w[3] = 0.0;
      }
    }
  }

  // Loads the rows of the 4 particles idx[0..3] and transposes them into 4 lane vectors.
  [[gnu::always_inline]] static inline void load4(const std::vector<double>& rows,
                                                  const std::uint32_t* idx, simd::V4& a,
                                                  simd::V4& b, simd::V4& c, simd::V4& d) {
    using simd::V4;
    simd::transpose(V4::load(&rows[4 * idx[0]]), V4::load(&rows[4 * idx[1]]),
                    V4::load(&rows[4 * idx[2]]), V4::load(&rows[4 * idx[3]]), a, b, c, d);
  }

  // Writes zero results for the pairs in [lo, hi) that do not touch and lists those that do.
  void filter_contacts(State& s, const NeighborList& nl, long long lo, long long hi,
                       std::vector<std::uint32_t>& list) {
    list.clear();
    const std::uint32_t* own = nl.owner().data();
    const std::uint32_t* par = nl.partner().data();
    PairBuffers& out = buffer_;
    for (long long k = lo; k < hi; ++k) {
      const double* a = &rows_x_[4 * own[k]];
      const double* b = &rows_x_[4 * par[k]];
      const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2], rs = a[3] + b[3];
      if (dx * dx + dy * dy + dz * dz < rs * rs) {
        list.push_back(static_cast<std::uint32_t>(k));
        continue;
      }
      std::fill_n(&out.fj[out.stride * k], out.stride, 0.0);
      if constexpr (kT) {
        std::fill_n(&out.ti[4 * k], 4, 0.0);
        s.pair_history.spring[k] = Vec3{};
      }
    }
  }

  // Four listed pairs (ks[0..3]) at once: the same IEEE operations, in the same order, as
  // pair_scalar with HertzBrilliantovNormal and KruggelEmdenTangential, so every lane has the
  // reference path's bits (tested). A lane out of contact is computed and masked to zero.
  template <bool kCached>
  [[gnu::always_inline]] inline void contacts4(State& s, const NeighborList& nl,
                                               const std::uint32_t* ks) {
    using simd::V4;
    const std::uint32_t own[4] = {nl.owner()[ks[0]], nl.owner()[ks[1]], nl.owner()[ks[2]],
                                  nl.owner()[ks[3]]};
    const std::uint32_t par[4] = {nl.partner()[ks[0]], nl.partner()[ks[1]], nl.partner()[ks[2]],
                                  nl.partner()[ks[3]]};
    V4 xi_, yi, zi, ri, xj, yj, zj, rj;
    load4(rows_x_, own, xi_, yi, zi, ri);
    load4(rows_x_, par, xj, yj, zj, rj);
    const V4 zero(0.0);
    const V4 dx = xi_ - xj, dy = yi - yj, dz = zi - zj;
    const V4 rsum = ri + rj;
    const V4 r2 = dx * dx + dy * dy + dz * dz;
    const simd::M4 contact = r2 < rsum * rsum;
    PairBuffers& out = buffer_;
    [[maybe_unused]] Vec3* spring = kT ? s.pair_history.spring.data() : nullptr;
    const int m0 = s.particles.material[0];
    const ContactParameters& cp = table_.pair(m0, m0);
    V4 vxi, vyi, vzi, mi, vxj, vyj, vzj, mj;
    load4(rows_v_, own, vxi, vyi, vzi, mi);
    load4(rows_v_, par, vxj, vyj, vzj, mj);
    const V4 r = simd::sqrt(r2);
    const V4 inv_r = V4(1.0) / r;
    const V4 nx = dx * inv_r, ny = dy * inv_r, nz = dz * inv_r;
    const V4 xi = rsum - r;
    const V4 sqrt_xi = simd::sqrt(xi);
    const V4 sqrt_reff =
        kCached ? V4::gather(pair_sqrt_reff_.data(), ks) : simd::sqrt(ri * rj / rsum);
    const V4 vx = vxi - vxj, vy = vyi - vyj, vz = vzi - vzj;
    const V4 xi_dot = -(vx * nx + vy * ny + vz * nz);
    // Normal: HertzBrilliantovNormal::force, lane by lane.
    const V4 fn_raw =
        V4(cp.hertz_factor) * sqrt_reff * sqrt_xi * (xi + V4(1.5 * cp.dissipation_A) * xi_dot);
    const V4 f_n = simd::select(fn_raw > zero, fn_raw, zero);
    V4 fx = nx * f_n, fy = ny * f_n, fz = nz * f_n;
    if constexpr (kT) {
      V4 wxi, wyi, wzi, pad_i, wxj, wyj, wzj, pad_j;
      load4(rows_w_, own, wxi, wyi, wzi, pad_i);
      load4(rows_w_, par, wxj, wyj, wzj, pad_j);
      const V4 half(0.5);
      const V4 l_i = ri - half * xi, l_j = rj - half * xi;
      const V4 ax = wxi * l_i + wxj * l_j, ay = wyi * l_i + wyj * l_j, az = wzi * l_i + wzj * l_j;
      const V4 vcx = vx - (ay * nz - az * ny), vcy = vy - (az * nx - ax * nz),
               vcz = vz - (ax * ny - ay * nx);
      const V4 dn = nx * vcx + ny * vcy + nz * vcz;
      const V4 vtx = vcx - nx * dn, vty = vcy - ny * dn, vtz = vcz - nz * dn;
      const V4 m_eff = kCached ? V4::gather(pair_m_eff_.data(), ks) : mi * mj / (mi + mj);
      // Tangential: KruggelEmdenTangential::force, lane by lane.
      V4 sx, sy, sz, pad;
      simd::transpose(simd::load3(&spring[ks[0]].x), simd::load3(&spring[ks[1]].x),
                      simd::load3(&spring[ks[2]].x), simd::load3(&spring[ks[3]].x), sx, sy, sz,
                      pad);
      const V4 s2 = sx * sx + sy * sy + sz * sz;
      const V4 ns = nx * sx + ny * sy + nz * sz;
      const V4 px = sx - nx * ns, py = sy - ny * ns, pz = sz - nz * ns;
      const V4 p2 = px * px + py * py + pz * pz;
      const V4 scale = simd::sqrt(s2 / p2);
      const simd::M4 has_spring = s2 > zero, has_proj = p2 > zero;
      sx = simd::select(has_spring, simd::select(has_proj, px * scale, zero), sx);
      sy = simd::select(has_spring, simd::select(has_proj, py * scale, zero), sy);
      sz = simd::select(has_spring, simd::select(has_proj, pz * scale, zero), sz);
      const V4 dt(s.dt);
      sx = sx + vtx * dt, sy = sy + vty * dt, sz = sz + vtz * dt;
      const V4 k_t = V4(cp.tangential_factor) * sqrt_reff * sqrt_xi;
      const V4 k_spring = V4(-2.0 / 3.0) * k_t;
      const V4 damp = V4(cp.tangential_damping) * simd::sqrt(m_eff * k_t);
      V4 ftx = sx * k_spring - vtx * damp, fty = sy * k_spring - vty * damp,
         ftz = sz * k_spring - vtz * damp;
      const V4 f2 = ftx * ftx + fty * fty + ftz * ftz;
      const V4 cap = V4(cp.friction) * f_n;
      const simd::M4 slip = f2 > cap * cap;
      if (!simd::none(slip && contact)) {  // most blocks of a jammed packing stick
        const V4 factor = cap / simd::sqrt(f2);
        ftx = simd::select(slip, ftx * factor, ftx);
        fty = simd::select(slip, fty * factor, fty);
        ftz = simd::select(slip, ftz * factor, ftz);
        const V4 reset = V4(-1.5) / k_t;
        sx = simd::select(slip, ftx * reset, sx);
        sy = simd::select(slip, fty * reset, sy);
        sz = simd::select(slip, ftz * reset, sz);
      }
      {
        V4 r0, r1, r2_, r3;
        simd::transpose(simd::select(contact, sx, zero), simd::select(contact, sy, zero),
                        simd::select(contact, sz, zero), zero, r0, r1, r2_, r3);
        simd::store3(&spring[ks[0]].x, r0), simd::store3(&spring[ks[1]].x, r1);
        simd::store3(&spring[ks[2]].x, r2_), simd::store3(&spring[ks[3]].x, r3);
      }
      fx = fx + ftx, fy = fy + fty, fz = fz + ftz;
      const V4 cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
      const V4 mli = -l_i, mlj = -l_j;
      store_rows(out.ti.data(), 4, 0, ks, simd::select(contact, cx * mli, zero),
                 simd::select(contact, cy * mli, zero), simd::select(contact, cz * mli, zero));
      store_rows(out.fj.data(), 8, 4, ks, simd::select(contact, cx * mlj, zero),
                 simd::select(contact, cy * mlj, zero), simd::select(contact, cz * mlj, zero));
    }
    store_rows(out.fj.data(), out.stride, 0, ks, simd::select(contact, fx, zero),
               simd::select(contact, fy, zero), simd::select(contact, fz, zero));
  }

  // Lanes (x, y, z) of the pairs ks[0..3] -> rows [x y z 0] at base + stride * k + offset.
  [[gnu::always_inline]] static inline void store_rows(double* base, std::size_t stride,
                                                       std::size_t offset, const std::uint32_t* ks,
                                                       simd::V4 x, simd::V4 y, simd::V4 z) {
    simd::V4 r0, r1, r2, r3;
    simd::transpose(x, y, z, simd::V4(0.0), r0, r1, r2, r3);
    r0.store(base + stride * ks[0] + offset), r1.store(base + stride * ks[1] + offset);
    r2.store(base + stride * ks[2] + offset), r3.store(base + stride * ks[3] + offset);
  }

  // Ordered gather: own pairs by partner, then reverse pairs by owner. Lane-wise vector adds
  // in this fixed order give the same bits as a scalar sum per component. Called inside a
  // parallel region: the loop is shared among its threads.
  void gather(ParticleArrays& p, const NeighborList& nl) const {
    using simd::V4;
    const std::uint32_t* off = nl.offset().data();
    const std::uint32_t* roff = nl.reverse_offset().data();
    const std::uint32_t* rpair = nl.reverse_pair().data();
    const double* fj = buffer_.fj.data();
    [[maybe_unused]] const double* ti = buffer_.ti.data();
    const std::size_t stride = buffer_.stride;
    const long long n = static_cast<long long>(p.size());
#pragma omp for schedule(static)
    for (long long i = 0; i < n; ++i) {
      V4 f(0.0), t(0.0);
      for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
        f = f + V4::load(fj + stride * k);
        if constexpr (kT) t = t + V4::load(ti + 4 * k);
      }
      for (std::uint32_t m = roff[i]; m < roff[i + 1]; ++m) {
        const std::size_t k = rpair[m];
        f = f - V4::load(fj + stride * k);
        if constexpr (kT) t = t + V4::load(fj + stride * k + 4);
      }
      p.force[i] += Vec3{f.lane(0), f.lane(1), f.lane(2)};
      if constexpr (kT) p.torque[i] += Vec3{t.lane(0), t.lane(1), t.lane(2)};
    }
  }

  MaterialTable table_;
  ContactTimeStepPolicy policy_;
  bool uniform_material_ = false;
  bool recording_ = false, recorded_ = false;
  std::vector<double> record_cap_, record_ft_;       // per pair, while recording (NaN: no contact)
  const NeighborList* evaluated_ = nullptr;          // the pair list of the last force evaluation
  std::vector<double> pair_sqrt_reff_, pair_m_eff_;  // per pair, when radii are fixed
  std::vector<std::vector<std::uint32_t>> compacted_;  // per thread: pairs in contact
  PairBuffers buffer_;
  std::vector<double> rows_x_, rows_v_, rows_w_;
};

}  // namespace granbeam
