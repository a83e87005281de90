#pragma once
// Particle-particle contacts: the pair loop, written once as a template over the normal and
// tangential laws, as the effect the simulation calls. Its parts:
// - the block plan and fold (sim/contact/contact_blocks.hpp): pairs summed per block of owners
//   into per-particle rows, reactions across blocks in slots of their own, folded in pair order,
//   so the sums have the same bits for any number of threads;
// - the near-pair cache of the vector kernel (sim/contact/near_pairs.hpp): the listed pairs within
//   a margin of touching, refiltered only when a particle has moved far enough, with the springs
//   in near order;
// - the laws, called through the contact-point evaluator (sim/contact/contact_point.hpp), one
//   pair at a time (the reference path) or kWidth at a time (the vector kernel, below). Near pairs
//   that do not touch contribute exact zeros (adding a zero leaves a sum unchanged) and get their
//   springs zeroed, so the touching pairs' sums are those of a list of the touching pairs alone.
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

#include "sim/contact/contact_blocks.hpp"
#include "sim/contact/contact_history.hpp"
#include "sim/contact/contact_point.hpp"
#include "sim/contact/contact_report.hpp"
#include "sim/contact/fused.hpp"
#include "sim/contact/hertz_brilliantov_normal.hpp"
#include "sim/contact/law_traits.hpp"
#include "sim/contact/materials.hpp"
#include "sim/contact/near_pairs.hpp"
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
  using Blocks = ContactBlocks<kT>;
  static constexpr std::size_t kRow = Blocks::kRow;  // doubles per accumulator row
  static constexpr std::uint32_t kBlock = Blocks::kBlock;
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
    return near_.reference();
  }
  double* position_rows(std::size_t n) override {
    if (!kHasVectorKernel || policy_.kernel != ContactKernel::Vectorized) return nullptr;
    resize_rows(n);
    rows_filled_ = true;
    return rows_x_.data();
  }

  void on_rebuild(State& s, const Workspace& w) override {
    near_.write_back_springs(s);  // in the old pair order, which remap_history below starts from
    blocks_.plan(s.particles.size(), w.neighbors);
    near_.plan(blocks_.pair_starts(), w.neighbors.skin(), policy_.radii_fixed);
    lw_.assign(static_cast<std::size_t>(blocks_.count()) * kLw, 0.0);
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
      near_.write_back_springs(s);
      near_.mark_stale();
    }
    if (vec) {
      resize_rows(p.size());
      // Radii changed outside an effect (a stage scaling them between steps).
      // The near pairs hold copies of the cache: refilter with a new one.
      if (policy_.radii_fixed && p.radius_version != cached_radius_version_)
        cache_pair_radii(p, nl), near_.mark_stale();
      refilter = near_.needs_refilter(w.motion_since_reference);
      if (refilter) near_.resize_reference(p.size());
    }
    blocks_.weigh(near_.counts());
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
      const auto [first, last] = blocks_.of_this_thread();
      const bool solo = omp_get_num_threads() == 1;
      for (long long b = first; b < last; ++b) {
        if constexpr (kHasVectorKernel) {
          if (vec) block_vector(s, nl, b, refilter);
        }
        if (!vec) block_scalar(s, nl, b);
        // Alone, this thread has run every block before b: b's cross slots are complete.
        if (solo)
          blocks_.fold(p, static_cast<std::size_t>(b) * kBlock, blocks_.block_end(b, p.size()),
                       assign_);
      }
      if (!solo) {  // every thread of the team takes this branch
#pragma omp barrier
        blocks_.fold_all(p, assign_);  // orphaned `omp for`
      }
    }
    rows_filled_ = false;
    if (refilter) near_.refiltered();
    if (vec) near_.hold_springs();
  }

  void sync_state(State& s, bool may_change) override {
    near_.write_back_springs(s);
    if (may_change) near_.mark_stale();  // the columns are refilled from pair_history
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
            Normal::contact_time(ma * mb / (ma + mb), r_min[a] * r_min[b] / (r_min[a] + r_min[b]),
                                 table_.pair(a, b).effective_modulus, policy_.reference_speed);
        if (t_c < t_min) {
          t_min = t_c;
          why =
              fmt::format("{} t_c = {:.4g} s of '{}'-'{}' at {:.3g} m/s", Normal::kContactTimeName,
                          t_c, m.name, table_.material(b).name, policy_.reference_speed);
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
    return s.pair_history.bytes() +
           (rows_x_.capacity() + lw_.capacity() + pair_sqrt_reff_.capacity() +
            pair_m_eff_.capacity()) *
               sizeof(double) +
           blocks_.bytes() + near_.bytes();
  }

  // Force evaluations that refiltered the near pairs (the others reused them).
  std::size_t near_refilters() const {
    return near_.refilters();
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
    const std::uint32_t* tgt = blocks_.target();
    double* acc = blocks_.rows();
    double lw[kLw] = {};
    int lane = 0;
    for (std::uint32_t k = blocks_.first_pair(b); k < blocks_.end_pair(b); ++k) {
      PairResult r;
      if (!pair_scalar(s, nl, k, r)) continue;
      add_row(acc + kRow * own[k], r.f, r.ti);
      add_row(acc + kRow * tgt[k], -r.f, r.tj);
      lw[lane] += fused_dot(r.f, r.d);
      lane = (lane + 1) % kLw;
    }
    std::copy_n(lw, kLw, &lw_[static_cast<std::size_t>(b) * kLw]);
  }

  // Block b through the vector kernel: refilters its near pairs first when asked (the springs of
  // the pairs that are not near are zeroed), then runs them kW at a time; the last group repeats
  // its last pair in the unused lanes, which store the same spring twice and add nothing.
  void block_vector(State& s, const NeighborList& nl, long long b, bool refilter) {
    const std::size_t nb = static_cast<std::size_t>(b);
    std::size_t count = near_.count(nb);
    if (refilter) {
      const std::size_t i0 = nb * kBlock, i1 = blocks_.block_end(b, s.particles.size());
      count = near_.refilter(s, nl, blocks_.target(), nb, blocks_.first_pair(b),
                             blocks_.end_pair(b), rows_x_.data(), i0, i1,
                             policy_.radii_fixed ? pair_sqrt_reff_.data() : nullptr,
                             policy_.radii_fixed ? pair_m_eff_.data() : nullptr, kW);
    }
    const std::uint32_t* lo = near_.own(nb);
    const std::uint32_t* lp = near_.par(nb);
    const std::uint32_t* lt = near_.tgt(nb);
    [[maybe_unused]] double* sx = kT ? near_.sx(nb) : nullptr;
    [[maybe_unused]] double* sy = kT ? near_.sy(nb) : nullptr;
    [[maybe_unused]] double* sz = kT ? near_.sz(nb) : nullptr;
    simd::Sums8 lw;
    unsigned q_lw = 0;  // touching pairs so far: the next one's sum is q_lw % 8
    for (std::size_t q = 0; q < count; q += kW) {
      const int valid = static_cast<int>(std::min<std::size_t>(kW, count - q));
      double* const spring[3] = {kT ? sx + q : nullptr, kT ? sy + q : nullptr,
                                 kT ? sz + q : nullptr};
      if (policy_.radii_fixed)
        q_lw = contacts<true>(s, spring, lo + q, lp + q, lt + q, near_.sqrt_reff(nb) + q,
                              near_.m_eff(nb) + q, valid, lw, q_lw);
      else
        q_lw =
            contacts<false>(s, spring, lo + q, lp + q, lt + q, nullptr, nullptr, valid, lw, q_lw);
    }
    lw.store(&lw_[static_cast<std::size_t>(b) * kLw]);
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

  // kW near pairs at once (spring: their springs' x, y and z columns with kT, own/par: particles,
  // tgt: row of the reaction): for the touching ones the same IEEE operations, in the same order,
  // as pair_scalar (the laws' force_lanes mirror their force), so every lane has the reference
  // path's bits (tested for every registered law: ContactLaws.EveryRegisteredLawPair_*); the others
  // get exact zeros (force, torques and spring). Lanes l < valid add their results to the rows in
  // lane order, and the touching ones f . d to lw, the q_lw-th touching pair of the block to sum
  // q_lw % 8; returns q_lw plus the touching lanes.
  template <bool kCached>
  [[gnu::always_inline]] inline unsigned contacts(
      State& s, [[maybe_unused]] double* const spring[3], const std::uint32_t* own,
      const std::uint32_t* par, const std::uint32_t* tgt,
      [[maybe_unused]] const double* sqrt_reff_c, [[maybe_unused]] const double* m_eff_c, int valid,
      simd::Sums8& lw, unsigned q_lw) {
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
    double* acc = blocks_.rows();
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
      sp = {V::load(spring[0]), V::load(spring[1]), V::load(spring[2])};
    }
    const ContactForceLanes<V> cf =
        contact_force_lanes<Normal, Tangential, FusedArithmetic>(cp, c, V(s.dt), sp);
    const Lanes3<V>& f = cf.f;
    if constexpr (kT) {
      simd::select(touch, sp.x, zero).store(spring[0]);
      simd::select(touch, sp.y, zero).store(spring[1]);
      simd::select(touch, sp.z, zero).store(spring[2]);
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
  Blocks blocks_;
  NearPairs<kT> near_;
  std::vector<Vec3> record_f_;    // per pair, while recording
  std::vector<double> lw_;        // per block and lane: sum of f_i . d
  AlignedVector<double> rows_x_;  // rows [x y z R], two per cache line
};

}  // namespace granbeam
