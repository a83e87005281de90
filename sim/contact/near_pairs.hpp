#pragma once
// The near-pair cache of the grain-pair vector kernel (sim/contact/particle_contacts.hpp).
//
// The kernel runs over a block's "near" pairs: the listed pairs that were within a margin (a
// fiftieth of the neighbour skin) of touching when they were last filtered. They are filtered
// again only when some particle has moved (or grown) by 0.45 margins since, which the drift
// measures against reference() (StepFusion::motion_reference), or after a neighbour rebuild; a
// pair that is not near cannot touch before then, and its spring was zeroed when it was filtered
// out. With a tangential history (kT) the cache keeps the near pairs' springs in near order
// (columns: plain vector loads and stores) and writes them back into the state's pair_history at
// each refilter, before a neighbour rebuild or a step of the reference path, and whenever the
// state is looked at from outside the step loop.
//
// Block b's lists start at base(b), a multiple of 8 (aligned 8-lane loads), with room for the
// padding of its last group of kWidth (which repeats its last pair) and for the compressed
// stores' overrun.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/core/aligned.hpp"
#include "sim/core/simd.hpp"
#include "sim/core/state.hpp"
#include "sim/engine/step_fusion.hpp"
#include "sim/neighbors/neighbor_list.hpp"

namespace granbeam {

template <bool kT>
class NearPairs {
 public:
  static constexpr double kNearFraction = 0.02;  // margin = kNearFraction x neighbour skin
  static constexpr double kNearValid = 0.45;     // refilter once motion >= kNearValid x margin
  static constexpr std::size_t kNearPad = 16;    // >= 8 (overrun) + 7 (padding) + 1

  // The lists for a new pair list whose blocks start at block_pairs (the last entry: the pair
  // count), with a margin from the neighbour skin; every block is refiltered before its next use.
  void plan(const std::vector<std::uint32_t>& block_pairs, double skin, bool radii_fixed) {
    const std::size_t nblocks = block_pairs.size() - 1;
    base_.resize(nblocks + 2);
    for (std::size_t b = 0; b < base_.size(); ++b) {
      const std::size_t first = b < block_pairs.size() ? block_pairs[b] : block_pairs.back();
      base_[b] = (first + 7) / 8 * 8 + kNearPad * b;
    }
    const std::size_t size = base_[nblocks + 1];
    k_.resize(size), own_.resize(size), par_.resize(size), tgt_.resize(size);
    if (radii_fixed) sqrt_reff_.resize(size), m_eff_.resize(size);
    if constexpr (kT) sx_.resize(size), sy_.resize(size), sz_.resize(size);
    count_.assign(nblocks, 0);
    margin_ = kNearFraction * skin;
    stale_ = true;
  }

  // Whether the lists must be refiltered before a kernel pass, given the largest motion since
  // reference() (NaN or negative: not measured).
  bool needs_refilter(double motion) const {
    return stale_ || !(motion >= 0.0 && motion < kNearValid * margin_);
  }
  void mark_stale() { stale_ = true; }
  // The refilter of a force evaluation is done (every block refiltered).
  void refiltered() { stale_ = false, ++refilters_; }
  std::size_t refilters() const { return refilters_; }
  void resize_reference(std::size_t n) { position_.resize(n), radius_.resize(n); }
  MotionReference reference() const { return {&position_, &radius_}; }

  std::size_t base(std::size_t b) const { return base_[b]; }
  std::size_t count(std::size_t b) const { return count_[b]; }
  const std::vector<std::uint32_t>& counts() const { return count_; }
  std::uint32_t* own(std::size_t b) { return own_.data() + base_[b]; }
  std::uint32_t* par(std::size_t b) { return par_.data() + base_[b]; }
  std::uint32_t* tgt(std::size_t b) { return tgt_.data() + base_[b]; }
  // The radii_fixed cache and the springs, in near order, from base(b).
  double* sqrt_reff(std::size_t b) { return sqrt_reff_.data() + base_[b]; }
  double* m_eff(std::size_t b) { return m_eff_.data() + base_[b]; }
  double* sx(std::size_t b) { return sx_.data() + base_[b]; }
  double* sy(std::size_t b) { return sy_.data() + base_[b]; }
  double* sz(std::size_t b) { return sz_.data() + base_[b]; }

  // Refilters block b: lists its pairs [k0, k1) that are within the margin of touching (rows:
  // [x y z R] per particle; tgt: the rows of the reactions), zeroes the springs of the others,
  // pads the last group of `width`, records the block's positions and radii as the reference,
  // and copies the radii_fixed cache (pair_sqrt_reff, pair_m_eff: per pair, or null) and the
  // springs into near order. Returns the number of near pairs.
  std::size_t refilter(State& s, const NeighborList& nl, const std::uint32_t* tgt, std::size_t b,
                       std::uint32_t k0, std::uint32_t k1, const double* rows, std::size_t i0,
                       std::size_t i1, const double* pair_sqrt_reff, const double* pair_m_eff,
                       int width) {
    if (springs_held_) write_back_block(s, b);
    const std::size_t at = base_[b];
    std::uint32_t *lk = k_.data() + at, *lo = own_.data() + at, *lp = par_.data() + at,
                  *lt = tgt_.data() + at;
    const std::size_t count = filter(s, nl, tgt, k0, k1, rows, lk, lo, lp, lt);
    count_[b] = static_cast<std::uint32_t>(count);
    for (std::size_t q = count; count > 0 && q % width; ++q)
      lk[q] = lk[count - 1], lo[q] = lo[count - 1], lp[q] = lp[count - 1], lt[q] = lt[count - 1];
    const ParticleArrays& p = s.particles;
    std::copy(p.position.begin() + i0, p.position.begin() + i1, position_.begin() + i0);
    std::copy(p.radius.begin() + i0, p.radius.begin() + i1, radius_.begin() + i0);
    // In near order (plain loads; the padding repeats the last pair).
    [[maybe_unused]] const Vec3* spring = kT ? s.pair_history.spring.data() : nullptr;
    const std::size_t padded = (count + width - 1) / width * width;
    for (std::size_t q = 0; q < padded; ++q) {
      if (pair_sqrt_reff) {
        sqrt_reff_[at + q] = pair_sqrt_reff[lk[q]];
        m_eff_[at + q] = pair_m_eff[lk[q]];
      }
      if constexpr (kT) {
        const Vec3& v = spring[lk[q]];
        sx_[at + q] = v.x, sy_[at + q] = v.y, sz_[at + q] = v.z;
      }
    }
    return count;
  }

  // The kernel has updated the columns: they hold newer springs than pair_history.
  void hold_springs() { springs_held_ = kT; }
  // Block b's near springs (the columns) back into pair_history.
  void write_back_block(State& s, std::size_t b) {
    if constexpr (kT) {
      const std::size_t at = base_[b];
      Vec3* spring = s.pair_history.spring.data();
      for (std::size_t q = 0; q < count_[b]; ++q)
        spring[k_[at + q]] = Vec3{sx_[at + q], sy_[at + q], sz_[at + q]};
    }
  }
  // All of them, when the columns hold newer springs than pair_history.
  void write_back_springs(State& s) {
    if (!springs_held_) return;
    for (std::size_t b = 0; b < count_.size(); ++b) write_back_block(s, b);
    springs_held_ = false;
  }

  std::size_t bytes() const {
    return (k_.capacity() + own_.capacity() + par_.capacity() + tgt_.capacity() +
            count_.capacity()) *
               sizeof(std::uint32_t) +
           base_.capacity() * sizeof(std::size_t) + position_.capacity() * sizeof(Vec3) +
           (radius_.capacity() + sqrt_reff_.capacity() + m_eff_.capacity() + sx_.capacity() +
            sy_.capacity() + sz_.capacity()) *
               sizeof(double);
  }

 private:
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

  // Lists the pairs [k, k_end) within margin_ of touching and zeroes the springs of the others;
  // returns their number.
  std::size_t filter(State& s, const NeighborList& nl, const std::uint32_t* tgt, std::uint32_t k,
                     std::uint32_t k_end, const double* rows, std::uint32_t* lk, std::uint32_t* lo,
                     std::uint32_t* lp, std::uint32_t* lt) {
    const std::uint32_t* own = nl.owner().data();
    const std::uint32_t* par = nl.partner().data();
    [[maybe_unused]] Vec3* spring = kT ? s.pair_history.spring.data() : nullptr;
    [[maybe_unused]] Vec3 sink;
    const double margin = margin_;
    std::size_t count = 0;
#if defined(GRANBEAM_SIMD_V8)
    using V = simd::V8;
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
      simd::load_rows(rows, own + k, xa, ya, za, ra);
      simd::load_rows(rows, par + k, xb, yb, zb, rb);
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
      const double* a = &rows[4 * std::size_t{i}];
      const double* c = &rows[4 * std::size_t{j}];
      const double dx = a[0] - c[0], dy = a[1] - c[1], dz = a[2] - c[2], rm = a[3] + c[3] + margin;
      const bool near = dx * dx + dy * dy + dz * dz < rm * rm;
      // Branch-free: which listed pairs are near follows no predictable pattern.
      lk[count] = k, lo[count] = i, lp[count] = j, lt[count] = tgt[k];
      count += near;
      if constexpr (kT) *(near ? &sink : &spring[k]) = Vec3{};
    }
    return count;
  }

  std::vector<std::size_t> base_;  // per block (and one past the last two): start of its lists
  double margin_ = 0.0;
  bool stale_ = true;
  bool springs_held_ = false;  // the columns hold newer springs than pair_history
  std::size_t refilters_ = 0;
  AlignedVector<std::uint32_t> k_, own_, par_, tgt_;
  std::vector<std::uint32_t> count_;
  std::vector<Vec3> position_;  // positions and radii at the last refilter
  std::vector<double> radius_;
  AlignedVector<double> sqrt_reff_, m_eff_;  // the radii_fixed cache, in near order
  AlignedVector<double> sx_, sy_, sz_;       // the springs in near order (kT)
};

}  // namespace granbeam
