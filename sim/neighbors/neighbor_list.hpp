#pragma once
// Cell grid + Verlet list with a skin (half list, i < j), correct for polydisperse radii:
// a pair is listed when |r_i - r_j| < R_i + R_j + skin. The list is rebuilt when the largest
// particle displacement plus radius growth since the last build exceeds skin/2 (or a wall's
// travel plus that displacement exceeds the skin).
#include <cstdint>
#include <vector>

#include "sim/core/particles.hpp"

namespace granbeam {

class NeighborList {
 public:
  explicit NeighborList(double skin = 0.0) : skin_(skin) {}

  void build(const ParticleArrays& p);
  // Records the reference positions only (scenes with walls but no particle contacts).
  void build_reference_only(const ParticleArrays& p);
  // True when some pair that was farther than its cutoff at build time may now touch.
  bool needs_rebuild(const ParticleArrays& p, double max_wall_travel) const;
  // Largest particle displacement plus radius growth since the last build.
  double max_motion_since_build(const ParticleArrays& p) const;
  // needs_rebuild for a motion (max_motion_since_build's value) computed elsewhere.
  bool needs_rebuild_for(double motion, double max_wall_travel) const {
    return motion > 0.5 * skin_ || motion + max_wall_travel > skin_;
  }
  // The positions and radii at the last build (the references of max_motion_since_build).
  const std::vector<Vec3>& position_at_build() const { return position_at_build_; }
  const std::vector<double>& radius_at_build() const { return radius_at_build_; }

  double skin() const { return skin_; }
  std::size_t pair_count() const { return partner_.size(); }
  std::size_t build_count() const { return builds_; }
  // Pairs are stored by owner i (ascending), partners j > i ascending within an owner.
  const std::vector<std::uint32_t>& owner() const { return owner_; }
  const std::vector<std::uint32_t>& partner() const { return partner_; }
  const std::vector<std::uint32_t>& offset() const { return offset_; }
  // For each particle j, the pair indices where j is the partner, ascending.
  const std::vector<std::uint32_t>& reverse_offset() const { return rev_offset_; }
  const std::vector<std::uint32_t>& reverse_pair() const { return rev_pair_; }

 private:
  double skin_;
  std::vector<std::uint32_t> owner_, partner_, offset_, rev_offset_, rev_pair_;
  std::vector<Vec3> position_at_build_;
  std::vector<double> radius_at_build_;
  std::size_t builds_ = 0;
};

// The largest particle displacement plus the largest radius growth relative to reference
// positions and radii (infinite when the sizes differ): what a list built at the reference may
// have missed. Threads give the serial value exactly (a maximum does not depend on the order).
double max_motion_since(const ParticleArrays& p, const std::vector<Vec3>& position_ref,
                        const std::vector<double>& radius_ref);

// The largest displacement of points (membrane vertices) since reference positions (infinite
// when the sizes differ); the same value for any thread count.
double max_displacement_since(const std::vector<Vec3>& position,
                              const std::vector<Vec3>& position_ref);

// Pair key from two stable ids, independent of order.
inline std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
  return a < b ? (std::uint64_t{a} << 32 | b) : (std::uint64_t{b} << 32 | a);
}

}  // namespace granbeam
