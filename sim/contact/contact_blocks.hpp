#pragma once
// The block plan and fold of the grain-pair loop (sim/contact/particle_contacts.hpp). Particles
// are split into fixed blocks of kBlock consecutive slots; the pairs of a block's owners are
// evaluated in pair order and summed at once into per-particle rows of kRow doubles, except the
// reactions on partners in another block, which go to a slot of their own (row n + slot) and are
// added after all blocks, each particle's in ascending pair order. Nothing of this depends on
// the thread count, so the sums have the same bits for any number of threads.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include <omp.h>

#include "sim/core/aligned.hpp"
#include "sim/core/simd.hpp"
#include "sim/core/state.hpp"
#include "sim/neighbors/neighbor_list.hpp"

namespace granbeam {

// kTorque: rows [f 0 torque 0] (8 doubles, one cache line), else [f 0].
template <bool kTorque>
class ContactBlocks {
 public:
  static constexpr std::size_t kRow = kTorque ? 8 : 4;
  // Particles per block: a fixed constant (part of the summation order), large enough that few
  // pairs cross blocks, small enough for two threads to share the blocks evenly.
  static constexpr std::uint32_t kBlock = 1024;

  // Blocks, targets and cross-block slots of a new pair list. Pair k (owner i, partner j) adds
  // its reaction to j's row when i and j share a block, else to row n + slot, where the slots
  // of partner j are consecutive, in ascending pair order (cross_offset_ is their CSR).
  void plan(std::size_t n, const NeighborList& nl) {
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
  }

  long long count() const { return static_cast<long long>(block_pairs_.size()) - 1; }
  // First pair of block b; pair_starts()[count()] is the pair count.
  const std::vector<std::uint32_t>& pair_starts() const { return block_pairs_; }
  std::uint32_t first_pair(long long b) const { return block_pairs_[b]; }
  std::uint32_t end_pair(long long b) const { return block_pairs_[b + 1]; }
  // Per pair: the row of its reaction (j, or n + cross slot).
  const std::uint32_t* target() const { return target_.data(); }
  double* rows() { return acc_.data(); }
  std::size_t block_end(long long b, std::size_t n) const {
    return std::min<std::size_t>(n, (static_cast<std::size_t>(b) + 1) * kBlock);
  }

  // The weights of_this_thread shares out: per block its near pairs (`near`, one count per
  // block), or its listed pairs while no block has any near pair.
  void weigh(const std::vector<std::uint32_t>& near) {
    const long long nblocks = count();
    block_weight_.resize(static_cast<std::size_t>(nblocks) + 1);
    double total = 0.0;
    for (long long b = 0; b < nblocks; ++b) total += near[b];
    const bool any = total > 0.0;
    total = 0.0;
    for (long long b = 0; b < nblocks; ++b)
      total += block_weight_[b] = any ? near[b] : block_pairs_[b + 1] - block_pairs_[b];
    block_weight_[nblocks] = total;
  }
  // This thread's blocks [first, last): contiguous shares of about equal kernel work (weigh);
  // block b goes to the thread its middle pair falls in. Owners precede partners, so blocks late
  // in the order own fewer pairs and equal block counts would leave one thread waiting; which
  // thread runs a block cannot change its bits.
  std::pair<long long, long long> of_this_thread() const {
    const long long nblocks = count();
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

  // Every block's fold, its particles shared among the threads of the parallel region this is
  // called in (ends with a barrier).
  void fold_all(ParticleArrays& p, bool assign) {
    const long long nblocks = count();
    // Eighths of blocks, so that two threads share even a single block.
    constexpr std::size_t kPart = kBlock / 8;
#pragma omp for schedule(static)
    for (long long u = 0; u < 8 * nblocks; ++u) {
      const long long b = u / 8;
      const std::size_t i0 = static_cast<std::size_t>(b) * kBlock + kPart * (u % 8);
      const std::size_t i1 = block_end(b, p.size());
      fold(p, std::min(i0, i1), std::min(i0 + kPart, i1), assign);
    }
  }

  // Adds the cross-block slots of particles i0..i1 (each particle's in ascending pair order) to
  // their rows, the rows to the particles' forces and torques (assign: sets them to 0.0 + the
  // row, the bits of zeroing, then adding), and clears both for the next evaluation.
  void fold(ParticleArrays& p, std::size_t i0, std::size_t i1, bool assign) {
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
      if (assign) {
        p.force[i] = Vec3{0.0 + a[0], 0.0 + a[1], 0.0 + a[2]};
        if constexpr (kTorque)
          p.torque[i] = Vec3{0.0 + a[4], 0.0 + a[5], 0.0 + a[6]};
        else
          p.torque[i] = Vec3{};
      } else {
        p.force[i] += Vec3{a[0], a[1], a[2]};
        if constexpr (kTorque) p.torque[i] += Vec3{a[4], a[5], a[6]};
      }
    }
  }

  std::size_t bytes() const {
    return acc_.capacity() * sizeof(double) +
           (target_.capacity() + cross_offset_.capacity() + block_pairs_.capacity() +
            slot_particle_.capacity()) *
               sizeof(std::uint32_t) +
           block_weight_.capacity() * sizeof(double);
  }

 private:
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

  std::vector<std::uint32_t> block_pairs_;    // first pair of block b; last: pair count
  std::vector<std::uint32_t> target_;         // per pair: j, or n + cross slot
  std::vector<std::uint32_t> cross_offset_;   // per particle: CSR of its cross slots
  std::vector<std::uint32_t> slot_particle_;  // per cross slot: its particle (the partner)
  std::vector<double> block_weight_;          // weigh
  AlignedVector<double> acc_;  // (n + slots) rows of kRow doubles, one cache line each (kRow 8)
};

}  // namespace granbeam
