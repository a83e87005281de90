#pragma once
// Particle-particle contacts: the pair loop, written once as a template over the normal and
// tangential laws. Particles are split into fixed blocks of kBlock consecutive slots; the pairs
// of a block's owners are evaluated in pair order and summed at once into per-particle rows,
// except the reactions on partners in another block, which go to a slot of their own and are
// added after all blocks, in pair order. Nothing of this depends on the thread count, so the
// result has the same bits for any number of threads.
//
// The vector kernel runs over a block's "near" pairs: the listed pairs that were within a margin
// (a fiftieth of the neighbour skin) of touching when they were last filtered. They are filtered
// again only when some particle has moved (or grown) by 0.45 margins since, which the drift
// measures (motion_reference), or after a neighbour rebuild; a pair that is not near cannot touch
// before then, and its spring was zeroed when it was filtered out. Near pairs that do not touch
// contribute exact zeros (adding a zero leaves a sum unchanged) and get their springs zeroed, so
// the touching pairs' sums are those of a list of the touching pairs alone. With a tangential
// history, the kernel keeps the near pairs' springs in near order (columns: plain vector loads
// and stores) and writes them back into the state's pair_history at each refilter, before a
// neighbour rebuild or a step of the reference path, and whenever the state is looked at from
// outside the step loop (sync_state).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>
#include <utility>

#include <fmt/format.h>
#include <omp.h>

#include "sim/contact/contact_history.hpp"
#include "sim/contact/contact_point.hpp"
#include "sim/contact/contact_report.hpp"
#include "sim/contact/fused.hpp"
#include "sim/contact/hertz_brilliantov_normal.hpp"
#include "sim/contact/law_traits.hpp"
#include "sim/contact/materials.hpp"
#include "sim/contact/time_scales.hpp"
#include "sim/core/aligned.hpp"
#include "sim/core/simd.hpp"
#include "sim/engine/effect.hpp"

namespace granbeam {

// Which implementation of the pair loop runs (`effects.contacts.kernel`).
enum class ContactKernel { Vectorized, Scalar };

// Time-step policy for contacts: dt_auto = auto_fraction * min(T_R, t_c) (docs/physics.md: 1/50),
// dt_max = limit_fraction * min(T_R, t_c); plus the pair-loop options.
struct ContactTimeStepPolicy {
  double reference_speed = 1.0;  // m/s, impact speed for t_c
  double auto_fraction = 0.02;
  double limit_fraction = 0.1;
  ContactKernel kernel = ContactKernel::Vectorized;
  bool radii_fixed = true;  // no radius growth: per-pair sqrt(R_eff) and m_eff are cached
};

template <class Normal, class Tangential>
class ParticleContacts final : public Effect, public ContactReport, public StepFusion {
  static constexpr bool kT = Tangential::kHasHistory;
  // The explicitly vectorised kernel runs for a normal law with a lane form (force_lanes).
  static constexpr bool kHasVectorKernel = kHasLanes<Normal>;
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
  MotionReference motion_reference() const override {
    if (!kHasVectorKernel || policy_.kernel != ContactKernel::Vectorized) return {};
    return {&near_position_, &near_radius_};
  }
  double* position_rows(std::size_t n) override {
    if (!kHasVectorKernel || policy_.kernel != ContactKernel::Vectorized) return nullptr;
    resize_rows(n);
    rows_filled_ = true;
    return rows_x_.data();
  }

  void on_rebuild(State& s, const Workspace& w) override {
    write_back_springs(s);  // in the old pair order, which remap_history below starts from
    plan_blocks(s.particles.size(), w.neighbors);
    near_margin_ = kNearFraction * w.neighbors.skin();
    near_stale_ = true;
    evaluated_ = nullptr;  // until the next force evaluation
    recorded_ = false;
    const ParticleArrays& p = s.particles;
    uniform_material_ = true;
    for (std::size_t i = 1; i < p.size(); ++i) uniform_material_ &= p.material[i] == p.material[0];
    if (policy_.radii_fixed) cache_pair_radii(p, w.neighbors);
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
    bool refilter = false;
    if (!vec) {
      // The reference path updates pair_history: the columns are refilled from it next time.
      write_back_springs(s);
      near_stale_ = true;
    }
    if (vec) {
      resize_rows(p.size());
      // Radii changed outside an effect (a stage scaling them between steps).
      // The near pairs hold copies of the cache: refilter with a new one.
      if (policy_.radii_fixed && p.radius_version != cached_radius_version_)
        cache_pair_radii(p, nl), near_stale_ = true;
      // NaN or a negative value (not measured) refilters too.
      refilter = near_stale_ || !(w.motion_since_reference >= 0.0 &&
                                  w.motion_since_reference < kNearValid * near_margin_);
      if (refilter) near_position_.resize(p.size()), near_radius_.resize(p.size());
    }
    const long long nblocks = static_cast<long long>(block_pairs_.size()) - 1;
    weigh_blocks(nblocks);
    // One parallel region: pack rows (vector kernel), then the blocks (contiguous shares of about
    // equal work per thread), then the fold of their rows into the particles, shared evenly;
    // with one thread each block is folded right after its pairs instead, while its rows are
    // still in cache (its cross-block slots come from blocks before it). Every pair's result is a
    // pure function of its own inputs, so the grouping of pairs into lanes cannot change any bit,
    // and a particle's fold adds the same terms in the same order wherever it runs.
#pragma omp parallel
    {
      // Rows the drift has not filled (position_rows): orphaned `omp for`, ends with a barrier.
      if (vec && !rows_filled_) pack_rows(p);
      const auto [first, last] = blocks_of_this_thread(nblocks);
      const bool solo = omp_get_num_threads() == 1;
      for (long long b = first; b < last; ++b) {
        if constexpr (kHasVectorKernel) {
          if (vec) block_vector(s, nl, b, refilter);
        }
        if (!vec) block_scalar(s, nl, b);
        // Alone, this thread has run every block before b: b's cross slots are complete.
        if (solo) fold_particles(p, static_cast<std::size_t>(b) * kBlock, block_end(b, p.size()));
      }
      if (!solo) {  // every thread of the team takes this branch
#pragma omp barrier
        fold_all(p, nblocks);  // orphaned `omp for`
      }
    }
    rows_filled_ = false;
    if (refilter) near_stale_ = false, ++near_refilters_;
    if constexpr (kT) springs_held_ = springs_held_ || vec;
  }

  void sync_state(State& s, bool may_change) override {
    write_back_springs(s);
    if (may_change) near_stale_ = true;  // the columns are refilled from pair_history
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
      const double xi = rsum - std::sqrt(fused_norm2(p.position[i] - p.position[j]));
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
                    (target_.capacity() + cross_offset_.capacity() + block_pairs_.capacity() +
                     slot_particle_.capacity()) *
                        sizeof(std::uint32_t) +
                    block_weight_.capacity() * sizeof(double);
    b += (near_k_.capacity() + near_own_.capacity() + near_par_.capacity() + near_tgt_.capacity() +
          near_count_.capacity()) *
             sizeof(std::uint32_t) +
         near_position_.capacity() * sizeof(Vec3) +
         (near_radius_.capacity() + near_sqrt_reff_.capacity() + near_m_eff_.capacity() +
          near_sx_.capacity() + near_sy_.capacity() + near_sz_.capacity()) *
             sizeof(double);
    return b;
  }

  // Force evaluations that refiltered the near pairs (the others reused them).
  std::size_t near_refilters() const {
    return near_refilters_;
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

  // sqrt(R_eff) and m_eff per pair (radii_fixed): pure functions of the two radii and masses,
  // computed exactly as in pair_scalar; recomputed when radii changed since (set_radius).
  void cache_pair_radii(const ParticleArrays& p, const NeighborList& nl) {
    const std::size_t npairs = nl.pair_count();
    pair_sqrt_reff_.resize(npairs);
    pair_m_eff_.resize(npairs);
    for (std::size_t k = 0; k < npairs; ++k) {
      const std::uint32_t i = nl.owner()[k], j = nl.partner()[k];
      pair_sqrt_reff_[k] = std::sqrt(p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]));
      pair_m_eff_[k] = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
    }
    cached_radius_version_ = p.radius_version;
  }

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
    for (std::size_t b = 0; b <= nblocks; ++b)
      block_pairs_[b] = n == 0 ? 0 : off[std::min<std::size_t>(b * kBlock, n)];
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
    slot_particle_.resize(slot);
    for (std::size_t j = 0; j < n; ++j)
      for (std::uint32_t m = cross_offset_[j]; m < cross_offset_[j + 1]; ++m)
        slot_particle_[m] = static_cast<std::uint32_t>(j);
    acc_.assign(kRow * (n + slot), 0.0);
    // Block b's near pairs start at near_base(b), a multiple of 8 (aligned 8-lane loads), with
    // room for the padding of its last group and for the compressed stores' overrun.
    const std::size_t near_size = near_base(nblocks + 1);
    near_k_.resize(near_size), near_own_.resize(near_size), near_par_.resize(near_size),
        near_tgt_.resize(near_size);
    if (policy_.radii_fixed) near_sqrt_reff_.resize(near_size), near_m_eff_.resize(near_size);
    if constexpr (kT)
      near_sx_.resize(near_size), near_sy_.resize(near_size), near_sz_.resize(near_size);
    near_count_.assign(nblocks, 0);
    lw_.assign(nblocks * kLw, 0.0);
  }

  // Reference implementation: one pair, plain scalar code (docs/physics.md formulas). Returns
  // whether the pair touches; a pair out of contact loses its spring.
  bool pair_scalar(State& s, const NeighborList& nl, std::size_t k, PairResult& out) {
    const ParticleArrays& p = s.particles;
    const std::uint32_t i = nl.owner()[k], j = nl.partner()[k];
    const Vec3 d = p.position[i] - p.position[j];
    const double rsum = p.radius[i] + p.radius[j];
    const double r2 = fused_norm2(d);
    if (r2 >= rsum * rsum) {
      if constexpr (kT) s.pair_history.spring[k] = Vec3{};
      return false;
    }
    const double r = std::sqrt(r2);
    ContactPoint c;
    c.n = d * (1.0 / r);  // from j to i
    c.xi = rsum - r;
    c.sqrt_xi = std::sqrt(c.xi);
    c.sqrt_reff = std::sqrt(p.radius[i] * p.radius[j] / rsum);
    c.v_rel = p.velocity[i] - p.velocity[j];
    // Lever arms to the contact point, b_ij = -(R_i - xi/2) n, b_ji = (R_j - xi/2) n.
    [[maybe_unused]] const double l_i = std::fma(-0.5, c.xi, p.radius[i]),
                                  l_j = std::fma(-0.5, c.xi, p.radius[j]);
    if constexpr (kT) {
      c.spin = fused_scale_add(p.angular_velocity[i], l_i, p.angular_velocity[j] * l_j);
      c.m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
    }
    const ContactParameters& cp = table_.pair(p.material[i], p.material[j]);
    Vec3 no_spring;
    const ContactForce cf = contact_force<Normal, Tangential, FusedArithmetic>(
        cp, c, s.dt, kT ? s.pair_history.spring[k] : no_spring);
    if (recording_) record_cap_[k] = cf.f_n;
    const Vec3 f = cf.f;
    Vec3 ti, tj;
    if constexpr (kT) {
      if (recording_) record_ft_[k] = norm(cf.f_t);
      ti = cf.n_x_ft * (-l_i);
      tj = cf.n_x_ft * (-l_j);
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
      lw[lane] += fused_dot(r.f, r.d);
      lane = (lane + 1) % kLw;
    }
    std::copy_n(lw, kLw, &lw_[static_cast<std::size_t>(b) * kLw]);
  }

  // Block b through the vector kernel: refilters its near pairs first when asked (the springs of
  // the pairs that are not near are zeroed), then runs them kW at a time; the last group repeats
  // its last pair in the unused lanes, which store the same spring twice and add nothing.
  void block_vector(State& s, const NeighborList& nl, long long b, bool refilter) {
    const std::size_t base = near_base(static_cast<std::size_t>(b));
    std::uint32_t* lk = near_k_.data() + base;
    std::uint32_t* lo = near_own_.data() + base;
    std::uint32_t* lp = near_par_.data() + base;
    std::uint32_t* lt = near_tgt_.data() + base;
    std::size_t count = near_count_[b];
    if (refilter) {
      if (springs_held_) write_back_block(s, b);
      count = filter_near(s, nl, b, lk, lo, lp, lt);
      near_count_[b] = static_cast<std::uint32_t>(count);
      for (std::size_t q = count; count > 0 && q % kW; ++q)
        lk[q] = lk[count - 1], lo[q] = lo[count - 1], lp[q] = lp[count - 1], lt[q] = lt[count - 1];
      const ParticleArrays& p = s.particles;
      const std::size_t i0 = static_cast<std::size_t>(b) * kBlock,
                        i1 = std::min<std::size_t>(p.size(), i0 + kBlock);
      std::copy(p.position.begin() + i0, p.position.begin() + i1, near_position_.begin() + i0);
      std::copy(p.radius.begin() + i0, p.radius.begin() + i1, near_radius_.begin() + i0);
      // In near order (plain loads; the padding repeats the last pair): the radii_fixed cache
      // of sqrt(R_eff) and m_eff, and the springs.
      [[maybe_unused]] const Vec3* spring = kT ? s.pair_history.spring.data() : nullptr;
      const std::size_t padded = (count + kW - 1) / kW * kW;
      for (std::size_t q = 0; q < padded; ++q) {
        if (policy_.radii_fixed) {
          near_sqrt_reff_[base + q] = pair_sqrt_reff_[lk[q]];
          near_m_eff_[base + q] = pair_m_eff_[lk[q]];
        }
        if constexpr (kT) {
          const Vec3& v = spring[lk[q]];
          near_sx_[base + q] = v.x, near_sy_[base + q] = v.y, near_sz_[base + q] = v.z;
        }
      }
    }
    simd::Sums8 lw;
    unsigned q_lw = 0;  // touching pairs so far: the next one's sum is q_lw % 8
    for (std::size_t q = 0; q < count; q += kW) {
      const int valid = static_cast<int>(std::min<std::size_t>(kW, count - q));
      if (policy_.radii_fixed)
        q_lw =
            contacts<true>(s, base + q, lo + q, lp + q, lt + q, near_sqrt_reff_.data() + base + q,
                           near_m_eff_.data() + base + q, valid, lw, q_lw);
      else
        q_lw =
            contacts<false>(s, base + q, lo + q, lp + q, lt + q, nullptr, nullptr, valid, lw, q_lw);
    }
    lw.store(&lw_[static_cast<std::size_t>(b) * kLw]);
  }

  // Block b's near springs (the columns) back into pair_history.
  void write_back_block(State& s, long long b) {
    if constexpr (kT) {
      const std::size_t base = near_base(static_cast<std::size_t>(b));
      Vec3* spring = s.pair_history.spring.data();
      for (std::size_t q = 0; q < near_count_[b]; ++q)
        spring[near_k_[base + q]] =
            Vec3{near_sx_[base + q], near_sy_[base + q], near_sz_[base + q]};
    }
  }
  // All of them, when the columns hold newer springs than pair_history.
  void write_back_springs(State& s) {
    if (!springs_held_) return;
    const long long nblocks = static_cast<long long>(near_count_.size());
    for (long long b = 0; b < nblocks; ++b) write_back_block(s, b);
    springs_held_ = false;
  }

  // Lists block b's near pairs (within near_margin_ of touching) and zeroes the springs of the
  // others; returns their number.
  std::size_t filter_near(State& s, const NeighborList& nl, long long b, std::uint32_t* lk,
                          std::uint32_t* lo, std::uint32_t* lp, std::uint32_t* lt) {
    const std::uint32_t* own = nl.owner().data();
    const std::uint32_t* par = nl.partner().data();
    const std::uint32_t* tgt = target_.data();
    [[maybe_unused]] Vec3* spring = kT ? s.pair_history.spring.data() : nullptr;
    [[maybe_unused]] Vec3 sink;
    const double margin = near_margin_;
    std::size_t count = 0;
    std::uint32_t k = block_pairs_[b];
    const std::uint32_t k_end = block_pairs_[b + 1];
#if defined(GRANBEAM_SIMD_V8)
    // Eight pairs at a time, lane by lane; the lists are compressed in registers (each store may
    // write up to 8 entries past the count: the block's part of the lists has room).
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
      const V dx = xa - xb, dy = ya - yb, dz = za - zb, rm = ra + rb + V(margin);
      const __mmask8 near = (dx * dx + dy * dy + dz * dz < rm * rm).m;
      put(lk + count, near, _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), iota));
      put(lo + count, near, ld(own + k));
      put(lp + count, near, ld(par + k));
      put(lt + count, near, ld(tgt + k));
      count += static_cast<std::size_t>(__builtin_popcount(near));
      if constexpr (kT) {
        // Zero the springs of the lanes not near: 8 springs are 24 consecutive doubles.
        const std::uint32_t off = kSpread[static_cast<__mmask8>(~near)];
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
      const double dx = a[0] - c[0], dy = a[1] - c[1], dz = a[2] - c[2], rm = a[3] + c[3] + margin;
      const bool near = dx * dx + dy * dy + dz * dz < rm * rm;
      // Branch-free: which listed pairs are near follows no predictable pattern.
      lk[count] = k, lo[count] = i, lp[count] = j, lt[count] = tgt[k];
      count += near;
      if constexpr (kT) *(near ? &sink : &spring[k]) = Vec3{};
    }
    return count;
  }

  // The weights blocks_of_this_thread shares out (the near pairs change during the parallel
  // region): block_weight_[b], their total at [nblocks].
  void weigh_blocks(long long nblocks) {
    block_weight_.resize(static_cast<std::size_t>(nblocks) + 1);
    double total = 0.0;
    for (long long b = 0; b < nblocks; ++b) total += near_count_[b];
    const bool near = total > 0.0;
    total = 0.0;
    for (long long b = 0; b < nblocks; ++b)
      total += block_weight_[b] = near ? near_count_[b] : block_pairs_[b + 1] - block_pairs_[b];
    block_weight_[nblocks] = total;
  }
  // This thread's blocks [first, last): contiguous shares of about equal kernel work, the near
  // pairs of the last refilter (before the first: the listed pairs); block b goes to the thread
  // its middle pair falls in. Owners precede partners, so blocks late in the order own fewer
  // pairs and equal block counts would leave one thread waiting; which thread runs a block
  // cannot change its bits.
  std::pair<long long, long long> blocks_of_this_thread(long long nblocks) const {
    const long long t = omp_get_thread_num(), nt = omp_get_num_threads();
    if (nt == 1) return {0, nblocks};
    const double total = block_weight_[nblocks];
    long long first = nblocks, last = nblocks;
    double before = 0.0;
    for (long long b = 0; b < nblocks; ++b) {
      const double w = block_weight_[b];
      const long long owner =
          total > 0.0 ? std::min(nt - 1, static_cast<long long>((before + 0.5 * w) / total *
                                                                static_cast<double>(nt)))
                      : b * nt / nblocks;
      before += w;
      if (owner == t && first == nblocks) first = b;
      if (owner > t) {
        last = b;
        break;
      }
    }
    return {first, std::max(first, last)};
  }

  std::size_t block_end(long long b, std::size_t n) const {
    return std::min<std::size_t>(n, (static_cast<std::size_t>(b) + 1) * kBlock);
  }

  // Every block's fold, its particles shared among the threads of the parallel region this is
  // called in (ends with a barrier).
  void fold_all(ParticleArrays& p, long long nblocks) {
    // Eighths of blocks, so that two threads share even a single block.
    constexpr std::size_t kPart = kBlock / 8;
#pragma omp for schedule(static)
    for (long long u = 0; u < 8 * nblocks; ++u) {
      const long long b = u / 8;
      const std::size_t i0 = static_cast<std::size_t>(b) * kBlock + kPart * (u % 8);
      const std::size_t i1 = block_end(b, p.size());
      fold_particles(p, std::min(i0, i1), std::min(i0 + kPart, i1));
    }
  }

  // Adds the cross-block slots of particles i0..i1 (each particle's in ascending pair order) to
  // their rows, the rows to the particles' forces and torques, and clears both for the next
  // evaluation.
  void fold_particles(ParticleArrays& p, std::size_t i0, std::size_t i1) {
    const std::size_t n = p.size();
    double* acc = acc_.data();
    // The slots first, in ascending order: each particle's in ascending pair order, as one flat
    // loop (a loop per particle over its 0, 1, 2 ... slots mispredicts its exit).
    const std::uint32_t* sp = slot_particle_.data();
    for (std::uint32_t m = cross_offset_[i0]; m < cross_offset_[i1]; ++m)
      add_and_clear(acc + kRow * sp[m], acc + kRow * (n + m));
    for (std::size_t i = i0; i < i1; ++i) {
      double a[kRow];
      take_row(a, acc + kRow * i);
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
    }
  }
  // Rows of one cache line, 4 doubles at a time (element-wise adds: the scalar adds' bits).
  static void add_and_clear(double* a, double* c) {
    using V4 = simd::V4;
    for (std::size_t e = 0; e < kRow; e += 4) {
      (V4::load(a + e) + V4::load(c + e)).store(a + e);
      V4(0.0).store(c + e);
    }
  }
  static void take_row(double* out, double* row) {
    using V4 = simd::V4;
    for (std::size_t e = 0; e < kRow; e += 4) {
      V4::load(row + e).store(out + e);
      V4(0.0).store(row + e);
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
    for (long long i = 0; i < n; ++i)
      write_position_row(p, static_cast<std::size_t>(i), &rows_x_[4 * i]);
  }

  // kW near pairs at once (at: their place in near order, own/par: particles, tgt: row of the
  // reaction): for the touching ones the same IEEE operations, in the same order, as pair_scalar
  // (the laws' force_lanes mirror their force), so every lane has the reference path's bits
  // (tested for every registered law: ContactLaws.EveryRegisteredLawPair_*); the others get exact
  // zeros (force, torques and spring). Lanes l < valid add their results to the rows in lane order,
  // and the touching ones f . d to lw, the q_lw-th touching pair of the block to sum q_lw % 8;
  // returns q_lw plus the touching lanes.
  template <bool kCached>
  [[gnu::always_inline]] inline unsigned contacts(
      State& s, [[maybe_unused]] std::size_t at, const std::uint32_t* own, const std::uint32_t* par,
      const std::uint32_t* tgt, [[maybe_unused]] const double* sqrt_reff_c,
      [[maybe_unused]] const double* m_eff_c, int valid, simd::Sums8& lw, unsigned q_lw) {
    V xi_, yi, zi, ri, xj, yj, zj, rj;
    simd::load_rows(rows_x_.data(), own, xi_, yi, zi, ri);
    simd::load_rows(rows_x_.data(), par, xj, yj, zj, rj);
    const V zero(0.0);
    const V dx = xi_ - xj, dy = yi - yj, dz = zi - zj;
    const V rsum = ri + rj;
    const V r2 = simd::mul_add(dx, dx, simd::mul_add(dy, dy, dz * dz));
    const auto touch = r2 < rsum * rsum;  // the reference path's test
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
    ContactLanes<V> c;
    c.n = {dx * inv_r, dy * inv_r, dz * inv_r};
    // A lane out of contact takes xi = 0: its normal force, k_t and damping are then exact zeros,
    // and so is its tangential force (its spring is zeroed below).
    c.xi = simd::select(touch, rsum - r, zero);
    c.sqrt_xi = simd::sqrt(c.xi);
    c.sqrt_reff = kCached ? V::load(sqrt_reff_c) : simd::sqrt(ri * rj / rsum);
    c.v_rel = {vxi - vxj, vyi - vyj, vzi - vzj};
    double* acc = acc_.data();
    Lanes3<V> sp;
    [[maybe_unused]] V l_i, l_j;
    if constexpr (kT) {
      V wxi, wyi, wzi, wxj, wyj, wzj;
      simd::load_vec3s_ahead(&p.angular_velocity.data()->x, own, wxi, wyi, wzi);
      simd::load_vec3s_behind(&p.angular_velocity.data()->x, par, wxj, wyj, wzj);
      const V half(0.5);
      l_i = simd::neg_mul_add(half, c.xi, ri), l_j = simd::neg_mul_add(half, c.xi, rj);
      c.spin = {simd::mul_add(wxi, l_i, wxj * l_j), simd::mul_add(wyi, l_i, wyj * l_j),
                simd::mul_add(wzi, l_i, wzj * l_j)};
      if constexpr (kCached) {
        c.m_eff = V::load(m_eff_c);
      } else {
        const V mi = V::gather(p.mass.data(), own), mj = V::gather(p.mass.data(), par);
        c.m_eff = mi * mj / (mi + mj);
      }
      sp = {V::load(near_sx_.data() + at), V::load(near_sy_.data() + at),
            V::load(near_sz_.data() + at)};
    }
    const ContactForceLanes<V> cf =
        contact_force_lanes<Normal, Tangential, FusedArithmetic>(cp, c, V(s.dt), sp);
    const Lanes3<V>& f = cf.f;
    if constexpr (kT) {
      simd::select(touch, sp.x, zero).store(near_sx_.data() + at);
      simd::select(touch, sp.y, zero).store(near_sy_.data() + at);
      simd::select(touch, sp.z, zero).store(near_sz_.data() + at);
      const Lanes3<V>& cr = cf.n_x_ft;
      // Torques -l_i n x F_t on i and -l_j n x F_t on j; j's row subtracts l_j n x F_t (the same
      // bits).
      const V mli = -l_i;
      simd::add_pair_rows8(acc, own, tgt, valid, f.x, f.y, f.z, cr.x * mli, cr.y * mli, cr.z * mli,
                           cr.x * l_j, cr.y * l_j, cr.z * l_j);
    } else {
      simd::add_pair_rows4(acc, own, tgt, valid, f.x, f.y, f.z);
    }
    return simd::add_selected_rotating(lw, q_lw, touch && simd::lanes_below(zero, valid),
                                       simd::mul_add(f.x, dx, simd::mul_add(f.y, dy, f.z * dz)));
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
  std::uint64_t cached_radius_version_ = 0;          // ParticleArrays::radius_version of them
  // The near pairs (see the top of this file): per block, from near_base(b).
  static constexpr double kNearFraction = 0.02;  // margin = kNearFraction x neighbour skin
  static constexpr double kNearValid = 0.45;     // refilter once motion >= kNearValid x margin
  static constexpr std::size_t kNearPad = 16;    // >= 8 (overrun) + 7 (padding) + 1
  std::size_t near_base(std::size_t b) const {
    const std::size_t first = b < block_pairs_.size() ? block_pairs_[b] : block_pairs_.back();
    return (first + 7) / 8 * 8 + kNearPad * b;
  }
  double near_margin_ = 0.0;
  bool near_stale_ = true;
  std::size_t near_refilters_ = 0;
  AlignedVector<std::uint32_t> near_k_, near_own_, near_par_, near_tgt_;
  std::vector<std::uint32_t> near_count_;
  std::vector<Vec3> near_position_;  // positions and radii at the last refilter
  std::vector<double> near_radius_;
  AlignedVector<double> near_sqrt_reff_, near_m_eff_;  // the radii_fixed cache, in near order
  AlignedVector<double> near_sx_, near_sy_, near_sz_;  // the springs in near order (kT)
  bool springs_held_ = false;                 // the columns hold newer springs than pair_history
  std::vector<Vec3> record_f_;                // per pair, while recording
  std::vector<std::uint32_t> block_pairs_;    // first pair of block b; last: pair count
  std::vector<std::uint32_t> target_;         // per pair: j, or n + cross slot
  std::vector<std::uint32_t> cross_offset_;   // per particle: CSR of its cross slots
  std::vector<std::uint32_t> slot_particle_;  // per cross slot: its particle (the partner)
  std::vector<double> block_weight_;          // weigh_blocks
  AlignedVector<double> acc_;     // (n + slots) rows of kRow doubles, one cache line each (kRow 8)
  std::vector<double> lw_;        // per block and lane: sum of f_i . d
  AlignedVector<double> rows_x_;  // rows [x y z R], two per cache line
};

}  // namespace granbeam
