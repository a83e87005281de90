#pragma once
// Particle-particle contacts: the pair loop, written once as a template over the normal and
// tangential laws. Particles are split into fixed blocks of kBlock consecutive slots; the pairs
// of a block's owners are evaluated in pair order and summed at once into per-particle rows,
// except the reactions on partners in another block, which go to a slot of their own and are
// added after all blocks, in pair order. Nothing of this depends on the thread count, so the
// result has the same bits for any number of threads.
#include <algorithm>
#include <array>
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

template <class Normal, class Tangential>
class ParticleContacts final : public Effect, public ContactReport {
  static constexpr bool kT = Tangential::kHasHistory;
  // The explicitly vectorised kernel implements exactly the Hertz-Brilliantov normal law.
  static constexpr bool kHasVectorKernel = std::is_same_v<Normal, HertzBrilliantovNormal>;
  using V = simd::Vd;  // 8 lanes with AVX-512, else 4
  static constexpr int kW = V::kWidth;
  // Doubles per accumulator row: [f 0 torque 0], or [f 0] without torques.
  static constexpr std::size_t kRow = kT ? 8 : 4;
  // Particles per block: a fixed constant (part of the summation order), large enough that few
  // pairs cross blocks, small enough for two threads to share the blocks evenly.
  static constexpr std::uint32_t kBlock = 1024;
  // The Love-Weber trace is summed in 8 lanes per block (pair q of a block's touching pairs in
  // lane q % 8) whatever the vector width, so that it has the same bits in every build.
  static constexpr int kLw = 8;
  static_assert(kLw % kW == 0);

 public:
  ParticleContacts(MaterialTable table, ContactTimeStepPolicy policy)
      : table_(std::move(table)), policy_(policy) {}

  std::string name() const override { return "contacts"; }
  bool needs_pair_list() const override { return true; }
  // The fold visits every particle, so it can set force and torque to 0.0 + the contact sum.
  bool can_assign_particle_forces() const override { return true; }
  void assign_particle_forces(bool on) override { assign_ = on; }
  double* position_rows(std::size_t n) override {
    if (!kHasVectorKernel || policy_.kernel != ContactKernel::Vectorized) return nullptr;
    resize_rows(n);
    rows_filled_ = true;
    return rows_x_.data();
  }

  void on_rebuild(State& s, const Workspace& w) override {
    const std::size_t npairs = w.neighbors.pair_count();
    plan_blocks(s.particles.size(), w.neighbors);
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
    const std::size_t npairs = nl.pair_count();
    recorded_ = recording_;
    evaluated_ = &nl;
    if (recording_) {
      // The reference path (same bits as the vector kernel), keeping F_n,cap, |F_t| and the force
      // per pair.
      record_cap_.assign(npairs, std::numeric_limits<double>::quiet_NaN());
      record_ft_.assign(npairs, 0.0);
      record_f_.assign(npairs, Vec3{});
    }
    bool vec = false;
    if constexpr (kHasVectorKernel)
      vec = policy_.kernel == ContactKernel::Vectorized && uniform_material_ && p.size() > 0 &&
            !recording_;
    if (vec) {
      resize_rows(p.size());
      const std::size_t nt = static_cast<std::size_t>(omp_get_max_threads());
      if (scratch_.size() < nt) scratch_.resize(nt);
      for (Scratch& sc : scratch_) sc.reserve(max_block_pairs_ + kW);
    }
    const long long nblocks = static_cast<long long>(block_pairs_.size()) - 1;
    // One parallel region: pack rows (vector kernel), then the blocks, then the fold of the
    // cross-block slots into the particles. Every pair's result is a pure function of its own
    // inputs, so the grouping of pairs into lanes cannot change any bit.
#pragma omp parallel
    {
      // Rows the drift has not filled (position_rows): orphaned `omp for`, ends with a barrier.
      if (vec && !rows_filled_) pack_rows(p);
#pragma omp for schedule(static)
      for (long long b = 0; b < nblocks; ++b) {
        if constexpr (kHasVectorKernel) {
          if (vec) {
            block_vector(s, nl, b, scratch_[static_cast<std::size_t>(omp_get_thread_num())]);
            continue;
          }
        }
        block_scalar(s, nl, b);
      }
      finalize(p);  // orphaned `omp for`
    }
    rows_filled_ = false;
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
    std::size_t b = s.pair_history.bytes() +
                    (rows_x_.capacity() + acc_.capacity() + lw_.capacity() +
                     pair_sqrt_reff_.capacity() + pair_m_eff_.capacity()) *
                        sizeof(double) +
                    (target_.capacity() + cross_offset_.capacity() + block_pairs_.capacity()) *
                        sizeof(std::uint32_t);
    for (const Scratch& sc : scratch_) b += sc.bytes();
    return b;
  }

  const MaterialTable& materials() const {
    return table_;
  }

  double love_weber_trace(const State& s) const override {
    // f_i . (x_c - x_i) + f_j . (x_c - x_j) = -f_i . (x_i - x_j) for f_j = -f_i; the pair loop
    // sums f_i . (x_i - x_j) per block and lane (lw_), in a fixed order.
    (void)s;
    if (!evaluated_) return 0.0;
    double t = 0.0;
    for (double x : lw_) t += x;
    return -t;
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
      const std::uint32_t i = evaluated_->owner()[k], j = evaluated_->partner()[k];
      out.push_back({i, j, record_f_[k], record_cap_[k], record_ft_[k],
                     table_.pair(p.material[i], p.material[j]).friction});
    }
  }

 private:
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "the kernel reads Vec3 arrays as doubles");
#if defined(GRANBEAM_SIMD_V8)
  // Lane mask of 8 pairs -> mask of their 24 spring doubles (3 per lane).
  static constexpr auto kSpread = [] {
    std::array<std::uint32_t, 256> t{};
    for (unsigned m = 0; m < 256; ++m)
      for (unsigned l = 0; l < 8; ++l)
        if (m >> l & 1u) t[m] |= 7u << (3 * l);
    return t;
  }();
#endif
  // One pair's results: force on i, torques on i and j, and d = x_i - x_j.
  struct PairResult {
    Vec3 f, ti, tj, d;
  };
  // Per thread: the touching pairs of the block at hand (pair, owner, partner, target).
  struct Scratch {
    std::vector<std::uint32_t> k, own, par, tgt;
    void reserve(std::size_t n) {
      if (k.size() >= n) return;
      k.resize(n), own.resize(n), par.resize(n), tgt.resize(n);
    }
    std::size_t bytes() const {
      return (k.capacity() + own.capacity() + par.capacity() + tgt.capacity()) *
             sizeof(std::uint32_t);
    }
  };

  // Blocks, targets and cross-block slots of a new pair list. Pair k (owner i, partner j) adds
  // its reaction to j's row when i and j share a block, else to row n + slot, where the slots
  // of partner j are consecutive, in ascending pair order (cross_offset_ is their CSR).
  void plan_blocks(std::size_t n, const NeighborList& nl) {
    const std::uint32_t* off = nl.offset().data();
    const std::uint32_t* own = nl.owner().data();
    const std::uint32_t* roff = nl.reverse_offset().data();
    const std::uint32_t* rpair = nl.reverse_pair().data();
    const std::size_t nblocks = (n + kBlock - 1) / kBlock;
    block_pairs_.resize(nblocks + 1);
    max_block_pairs_ = 0;
    for (std::size_t b = 0; b <= nblocks; ++b) {
      block_pairs_[b] = n == 0 ? 0 : off[std::min<std::size_t>(b * kBlock, n)];
      if (b > 0)
        max_block_pairs_ =
            std::max<std::size_t>(max_block_pairs_, block_pairs_[b] - block_pairs_[b - 1]);
    }
    target_.resize(nl.pair_count());
    cross_offset_.assign(n + 1, 0);
    std::uint32_t slot = 0;
    for (std::size_t j = 0; j < n; ++j) {
      for (std::uint32_t m = roff[j]; m < roff[j + 1]; ++m) {
        const std::uint32_t k = rpair[m];
        target_[k] = own[k] / kBlock == j / kBlock ? static_cast<std::uint32_t>(j)
                                                   : static_cast<std::uint32_t>(n) + slot++;
      }
      cross_offset_[j + 1] = slot;
    }
    acc_.assign(kRow * (n + slot), 0.0);
    lw_.assign(nblocks * kLw, 0.0);
  }

  // Reference implementation: one pair, plain scalar code (physics.md formulas). Returns whether
  // the pair touches; a pair out of contact loses its spring.
  bool pair_scalar(State& s, const NeighborList& nl, std::size_t k, PairResult& out) {
    const ParticleArrays& p = s.particles;
    const std::uint32_t i = nl.owner()[k], j = nl.partner()[k];
    const Vec3 d = p.position[i] - p.position[j];
    const double rsum = p.radius[i] + p.radius[j];
    const double r2 = norm2(d);
    if (r2 >= rsum * rsum) {
      if constexpr (kT) s.pair_history.spring[k] = Vec3{};
      return false;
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
    if (recording_) record_f_[k] = f;
    out = {f, ti, tj, d};
    return true;
  }

  // Row a += [f 0 t 0] (or [f 0]), component by component: the vector kernel's adds.
  static void add_row(double* a, const Vec3& f, const Vec3& t) {
    a[0] += f.x, a[1] += f.y, a[2] += f.z, a[3] += 0.0;
    if constexpr (kT) a[4] += t.x, a[5] += t.y, a[6] += t.z, a[7] += 0.0;
  }

  // The pairs of block b through the reference path, summed in the vector kernel's order.
  void block_scalar(State& s, const NeighborList& nl, long long b) {
    const std::uint32_t* own = nl.owner().data();
    double* acc = acc_.data();
    double lw[kLw] = {};
    int lane = 0;
    for (std::uint32_t k = block_pairs_[b]; k < block_pairs_[b + 1]; ++k) {
      PairResult r;
      if (!pair_scalar(s, nl, k, r)) continue;
      add_row(acc + kRow * own[k], r.f, r.ti);
      add_row(acc + kRow * target_[k], -r.f, r.tj);
      lw[lane] += r.f.x * r.d.x + r.f.y * r.d.y + r.f.z * r.d.z;
      lane = (lane + 1) % kLw;
    }
    std::copy_n(lw, kLw, &lw_[static_cast<std::size_t>(b) * kLw]);
  }

  // Lists block b's touching pairs (springs of the others are zeroed), then runs them through
  // the vector kernel kW at a time; the last group repeats its last pair in the unused lanes,
  // which store the same spring twice and add nothing.
  void block_vector(State& s, const NeighborList& nl, long long b, Scratch& sc) {
    const std::uint32_t* own = nl.owner().data();
    const std::uint32_t* par = nl.partner().data();
    const std::uint32_t* tgt = target_.data();
    [[maybe_unused]] Vec3* spring = kT ? s.pair_history.spring.data() : nullptr;
    [[maybe_unused]] Vec3 sink;
    std::uint32_t* lk = sc.k.data();
    std::uint32_t* lo = sc.own.data();
    std::uint32_t* lp = sc.par.data();
    std::uint32_t* lt = sc.tgt.data();
    std::size_t count = 0;
    std::uint32_t k = block_pairs_[b];
    const std::uint32_t k_end = block_pairs_[b + 1];
#if defined(GRANBEAM_SIMD_V8)
    // Eight pairs at a time: the same touch test, lane by lane; the lists are compressed in
    // registers (each store may write up to 8 entries past the count: the scratch has room).
    const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    auto ld = [](const std::uint32_t* a) {
      return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a));
    };
    auto put = [](std::uint32_t* a, __mmask8 m, __m256i v) {
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(a), _mm256_maskz_compress_epi32(m, v));
    };
    for (; k + 8 <= k_end; k += 8) {
      V xa, ya, za, ra, xb, yb, zb, rb;
      simd::load_rows(rows_x_.data(), own + k, xa, ya, za, ra);
      simd::load_rows(rows_x_.data(), par + k, xb, yb, zb, rb);
      const V dx = xa - xb, dy = ya - yb, dz = za - zb, rs = ra + rb;
      const __mmask8 touch = (dx * dx + dy * dy + dz * dz < rs * rs).m;
      put(lk + count, touch, _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), iota));
      put(lo + count, touch, ld(own + k));
      put(lp + count, touch, ld(par + k));
      put(lt + count, touch, ld(tgt + k));
      count += static_cast<std::size_t>(__builtin_popcount(touch));
      if constexpr (kT) {
        // Zero the springs of the lanes out of contact: 8 springs are 24 consecutive doubles.
        const std::uint32_t off = kSpread[static_cast<__mmask8>(~touch)];
        if (off) {
          double* sp = &spring[k].x;
          const __m512d z = _mm512_setzero_pd();
          _mm512_mask_storeu_pd(sp, static_cast<__mmask8>(off), z);
          _mm512_mask_storeu_pd(sp + 8, static_cast<__mmask8>(off >> 8), z);
          _mm512_mask_storeu_pd(sp + 16, static_cast<__mmask8>(off >> 16), z);
        }
      }
    }
#endif
    for (; k < k_end; ++k) {
      const std::uint32_t i = own[k], j = par[k];
      const double* a = &rows_x_[4 * std::size_t{i}];
      const double* c = &rows_x_[4 * std::size_t{j}];
      const double dx = a[0] - c[0], dy = a[1] - c[1], dz = a[2] - c[2], rs = a[3] + c[3];
      const bool touch = dx * dx + dy * dy + dz * dz < rs * rs;
      // Branch-free: a quarter of the listed pairs do not touch, in no predictable pattern.
      lk[count] = k, lo[count] = i, lp[count] = j, lt[count] = tgt[k];
      count += touch;
      if constexpr (kT) *(touch ? &sink : &spring[k]) = Vec3{};
    }
    if (count == 0) {
      std::fill_n(&lw_[static_cast<std::size_t>(b) * kLw], kLw, 0.0);
      return;
    }
    for (std::size_t q = count; q % kW; ++q)
      lk[q] = lk[count - 1], lo[q] = lo[count - 1], lp[q] = lp[count - 1], lt[q] = lt[count - 1];
    V lw[kLw / kW];
    for (V& l : lw) l = V(0.0);
    for (std::size_t q = 0; q < count; q += kW) {
      const int valid = static_cast<int>(std::min<std::size_t>(kW, count - q));
      V& l = lw[q / kW % (kLw / kW)];
      if (policy_.radii_fixed)
        contacts<true>(s, lk + q, lo + q, lp + q, lt + q, valid, l);
      else
        contacts<false>(s, lk + q, lo + q, lp + q, lt + q, valid, l);
    }
    for (int h = 0; h < kLw / kW; ++h)
      lw[h].store(&lw_[static_cast<std::size_t>(b) * kLw + h * kW]);
  }

  // Adds every particle's cross-block slots (ascending pair order) to its row, the row to the
  // particle's force and torque, and clears both for the next evaluation. Called inside a
  // parallel region: the loop is shared among its threads.
  void finalize(ParticleArrays& p) {
    const long long n = static_cast<long long>(p.size());
    double* acc = acc_.data();
    const std::uint32_t* co = cross_offset_.data();
#pragma omp for schedule(static)
    for (long long i = 0; i < n; ++i) {
      double* a = acc + kRow * i;
      for (std::uint32_t m = co[i]; m < co[i + 1]; ++m) {
        double* c = acc + kRow * (n + m);
        for (std::size_t e = 0; e < kRow; ++e) a[e] += c[e], c[e] = 0.0;
      }
      if (assign_) {  // 0.0 + x: the bits of zeroing, then adding
        p.force[i] = Vec3{0.0 + a[0], 0.0 + a[1], 0.0 + a[2]};
        if constexpr (kT)
          p.torque[i] = Vec3{0.0 + a[4], 0.0 + a[5], 0.0 + a[6]};
        else
          p.torque[i] = Vec3{};
      } else {
        p.force[i] += Vec3{a[0], a[1], a[2]};
        if constexpr (kT) p.torque[i] += Vec3{a[4], a[5], a[6]};
      }
      for (std::size_t e = 0; e < kRow; ++e) a[e] = 0.0;
    }
  }

  // Particle rows [x y z R]: one 4-wide load per particle (velocities are read in place).
  void resize_rows(std::size_t n) {
    rows_x_.resize(4 * n);
  }
  // Called inside a parallel region: the loop is shared among its threads.
  void pack_rows(const ParticleArrays& p) {
    const long long n = static_cast<long long>(p.size());
#pragma omp for schedule(static)
    for (long long i = 0; i < n; ++i) {
      double* x = &rows_x_[4 * i];
      x[0] = p.position[i].x, x[1] = p.position[i].y, x[2] = p.position[i].z, x[3] = p.radius[i];
    }
  }

  // kW listed touching pairs at once (ks: pair, own/par: particles, tgt: row of the reaction):
  // the same IEEE operations, in the same order, as pair_scalar with HertzBrilliantovNormal
  // and KruggelEmdenTangential, so every lane has the reference path's bits (tested). Lanes
  // l < valid add their results to the rows in lane order and f . d to lw.
  template <bool kCached>
  [[gnu::always_inline]] inline void contacts(State& s, const std::uint32_t* ks,
                                              const std::uint32_t* own, const std::uint32_t* par,
                                              const std::uint32_t* tgt, int valid, V& lw) {
    V xi_, yi, zi, ri, xj, yj, zj, rj;
    simd::load_rows(rows_x_.data(), own, xi_, yi, zi, ri);
    simd::load_rows(rows_x_.data(), par, xj, yj, zj, rj);
    const V zero(0.0);
    const V dx = xi_ - xj, dy = yi - yj, dz = zi - zj;
    const V rsum = ri + rj;
    const V r2 = dx * dx + dy * dy + dz * dz;
    [[maybe_unused]] double* spring = kT ? &s.pair_history.spring.data()->x : nullptr;
    const int m0 = s.particles.material[0];
    const ContactParameters& cp = table_.pair(m0, m0);
    const ParticleArrays& p = s.particles;
    V vxi, vyi, vzi, vxj, vyj, vzj;
    // Owners precede their partners (i < j), so the owner's full-width read stays within the
    // array (i <= n - 2) and so does the partner's read from one double before (j >= 1).
    simd::load_vec3s_ahead(&p.velocity.data()->x, own, vxi, vyi, vzi);
    simd::load_vec3s_behind(&p.velocity.data()->x, par, vxj, vyj, vzj);
    const V r = simd::sqrt(r2);
    const V inv_r = V(1.0) / r;
    const V nx = dx * inv_r, ny = dy * inv_r, nz = dz * inv_r;
    const V xi = rsum - r;
    const V sqrt_xi = simd::sqrt(xi);
    const V sqrt_reff =
        kCached ? V::gather(pair_sqrt_reff_.data(), ks) : simd::sqrt(ri * rj / rsum);
    const V vx = vxi - vxj, vy = vyi - vyj, vz = vzi - vzj;
    const V xi_dot = -(vx * nx + vy * ny + vz * nz);
    // Normal: HertzBrilliantovNormal::force, lane by lane.
    const V fn_raw =
        V(cp.hertz_factor) * sqrt_reff * sqrt_xi * (xi + V(1.5 * cp.dissipation_A) * xi_dot);
    const V f_n = simd::select(fn_raw > zero, fn_raw, zero);
    V fx = nx * f_n, fy = ny * f_n, fz = nz * f_n;
    double* acc = acc_.data();
    if constexpr (kT) {
      V wxi, wyi, wzi, wxj, wyj, wzj;
      simd::load_vec3s_ahead(&p.angular_velocity.data()->x, own, wxi, wyi, wzi);
      simd::load_vec3s_behind(&p.angular_velocity.data()->x, par, wxj, wyj, wzj);
      const V half(0.5);
      const V l_i = ri - half * xi, l_j = rj - half * xi;
      const V ax = wxi * l_i + wxj * l_j, ay = wyi * l_i + wyj * l_j, az = wzi * l_i + wzj * l_j;
      const V vcx = vx - (ay * nz - az * ny), vcy = vy - (az * nx - ax * nz),
              vcz = vz - (ax * ny - ay * nx);
      const V dn = nx * vcx + ny * vcy + nz * vcz;
      const V vtx = vcx - nx * dn, vty = vcy - ny * dn, vtz = vcz - nz * dn;
      V m_eff;
      if constexpr (kCached) {
        m_eff = V::gather(pair_m_eff_.data(), ks);
      } else {
        const V mi = V::gather(p.mass.data(), own), mj = V::gather(p.mass.data(), par);
        m_eff = mi * mj / (mi + mj);
      }
      // Tangential: KruggelEmdenTangential::force, lane by lane.
      V sx, sy, sz, ftx, fty, ftz;
      simd::load_vec3s(spring, ks, sx, sy, sz);
      Tangential::force_lanes(cp, sqrt_reff, sqrt_xi, m_eff, f_n, nx, ny, nz, vtx, vty, vtz,
                              V(s.dt), sx, sy, sz, ftx, fty, ftz);
      simd::store_vec3s(spring, ks, sx, sy, sz);
      fx = fx + ftx, fy = fy + fty, fz = fz + ftz;
      const V cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
      // Torques -l_i c on i and -l_j c on j; j's row subtracts l_j c (the same bits).
      const V mli = -l_i;
      simd::add_pair_rows8(acc, own, tgt, valid, fx, fy, fz, cx * mli, cy * mli, cz * mli, cx * l_j,
                           cy * l_j, cz * l_j);
    } else {
      simd::add_pair_rows4(acc, own, tgt, valid, fx, fy, fz);
    }
    lw = lw + simd::select(simd::lanes_below(zero, valid), fx * dx + fy * dy + fz * dz, zero);
  }

  MaterialTable table_;
  ContactTimeStepPolicy policy_;
  bool uniform_material_ = false;
  bool recording_ = false, recorded_ = false;
  bool assign_ = false;       // the fold sets the particle forces instead of adding (first effect)
  bool rows_filled_ = false;  // the drift has written rows_x_ for the next add_forces
  std::vector<double> record_cap_, record_ft_;       // per pair, while recording (NaN: no contact)
  const NeighborList* evaluated_ = nullptr;          // the pair list of the last force evaluation
  std::vector<double> pair_sqrt_reff_, pair_m_eff_;  // per pair, when radii are fixed
  std::vector<Scratch> scratch_;                     // per thread
  std::vector<Vec3> record_f_;                       // per pair, while recording
  std::vector<std::uint32_t> block_pairs_;           // first pair of block b; last: pair count
  std::size_t max_block_pairs_ = 0;
  std::vector<std::uint32_t> target_;        // per pair: j, or n + cross slot
  std::vector<std::uint32_t> cross_offset_;  // per particle: CSR of its cross slots
  std::vector<double> acc_;                  // (n + slots) rows of kRow doubles
  std::vector<double> lw_;                   // per block and lane: sum of f_i . d
  std::vector<double> rows_x_;
};

}  // namespace granbeam
