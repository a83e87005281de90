#pragma once
// The step loop: velocity Verlet around the scene's effects, with displacement-triggered
// neighbour rebuilds. Owns the state, the effects and the derived workspace.
#include <optional>

#include "sim/engine/effect.hpp"
#include "sim/engine/time_step.hpp"

namespace granbeam {

class Simulation {
 public:
  Simulation(State state, EffectList effects, double skin);

  // Picks dt (auto or the user's, checked against every effect's limit), builds the lists and
  // computes the forces of the initial state.
  void initialize(std::optional<double> user_dt, bool dt_override);
  // Uses forces already present in the state (exact restart) instead of recomputing them.
  void initialize_from_checkpoint(double dt);
  void step();

  // With deferred kicks on, step() leaves the particles' second half kick pending and the next
  // step() does it in the same pass as its first one (the same operations, so the same bits).
  // Every access to the state below applies a pending kick first and has the effects write back
  // what they keep of it elsewhere (Effect::sync_state; the non-const one also drops those
  // copies); step_count() and time() need neither. Turning deferral off applies a pending kick.
  void set_deferred_kicks(bool on);
  long long step_count() const { return state_.step; }
  double time() const { return state_.time; }

  const State& state() const {
    settle();
    return state_;
  }
  State& state() {
    settle(true);
    return state_;
  }
  const EffectList& effects() const { return effects_; }
  const Workspace& workspace() const { return ws_; }
  const TimeStepChoice& time_step() const { return dt_choice_; }
  std::vector<StabilityLimit> stability_limits() const;

  double kinetic_energy() const;  // these four apply a pending kick too
  double potential_energy() const;
  std::vector<Observable> observables() const;
  // Bytes held for per-contact history (0 for a frictionless scene).
  std::size_t tangential_history_bytes() const;
  std::size_t neighbor_builds() const { return ws_.neighbors.build_count(); }
  void set_threads(int n) { ws_.threads = n; }

 private:
  // motion: the particles' max_motion_since the last build when the drift computed it, else < 0.
  void rebuild_if_needed(bool force, double motion = -1.0);
  void compute_forces();
  // Applies a pending second half kick and syncs the effects' copies (may_change: the caller may
  // change the state). What it completes is the state step() left, which is what a caller of
  // the const accessors sees: logically const.
  void settle(bool may_change = false) const { const_cast<Simulation*>(this)->sync(may_change); }
  void sync(bool may_change);

  State state_;
  EffectList effects_;
  Workspace ws_;
  TimeStepChoice dt_choice_;
  std::vector<StepFusion*> fused_;  // the effects with StepFusion, in effect order
  bool first_assigns_ = false;      // the first effect sets the particle forces (no zeroing pass)
  bool radii_change_ = false;       // some effect changes radii in advance(): no fused drift
  bool defer_kicks_ = false;        // set_deferred_kicks
  bool kick_pending_ = false;       // the particles' second half kick of the last step is not done
};

}  // namespace granbeam
