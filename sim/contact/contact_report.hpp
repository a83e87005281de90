#pragma once
// What the contact effects report about the contacts of their last force evaluation, for
// measurements (Love-Weber stress, contact snapshots). Read only; never used by the dynamics.
#include <cstdint>
#include <vector>

#include "sim/core/state.hpp"

namespace granbeam {

// One grain-grain contact as the contact law computed it: particle rows i < j, the total force on
// i from j (normal + tangential), the normal force the tangential law capped against (F_n,cap:
// the Coulomb limit is mu F_n,cap) and |F_t| as the law returned it.
struct GrainPairRecord {
  std::uint32_t i = 0, j = 0;
  Vec3 force_on_i;
  double normal_cap = 0.0;  // N
  double tangential = 0.0;  // N
  double friction = 0.0;    // mu of the pair
};

class ContactReport {
 public:
  virtual ~ContactReport() = default;
  // Sum over this effect's grain contacts c, and over the grains i of each, of f_c . (x_c - x_i)
  // (f_c the force on grain i, x_c the contact point), from the last force evaluation: the trace
  // of the Love-Weber sum V sigma (N m).
  virtual double love_weber_trace(const State&) const = 0;
  // Grain-grain effects only: while on, force evaluations also keep what grain_pairs reports.
  virtual void set_recording(bool) {}
  // Whether the last force evaluation was recorded.
  virtual bool recorded() const { return false; }
  // The contacts of the last (recorded) force evaluation, ascending (i, j).
  virtual void grain_pairs(const State&, std::vector<GrainPairRecord>&) const {}
};

}  // namespace granbeam
