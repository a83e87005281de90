#pragma once
// An effect is one physical contribution a scene asks for (contacts, gravity, walls, ...).
// The engine builds exactly the effects a scene lists and calls nothing else: an absent effect
// costs no branch, no memory and no output. Calls are per step, never per particle or contact.
// An effect that joins the simulation's own particle passes also has StepFusion
// (sim/engine/step_fusion.hpp).
#include <memory>
#include <string>
#include <vector>

#include "sim/core/state.hpp"
#include "sim/engine/step_fusion.hpp"
#include "sim/neighbors/neighbor_list.hpp"

namespace granbeam {

// A limit on the time step declared by an effect (docs/physics.md, "Time step").
struct StabilityLimit {
  std::string effect;    // which effect
  std::string reason;    // e.g. "Rayleigh time T_R = 5.7e-05 s of material 'grain'"
  double dt_max = 0.0;   // s, hard limit: a user dt above it is refused
  double dt_auto = 0.0;  // s, what the automatic selector takes
};

// Derived data shared by effects within a step; rebuilt from the state, never checkpointed.
struct Workspace {
  NeighborList neighbors;
  bool has_neighbors = false;
  int threads = 1;
  // The particles' max_motion_since the positions and radii of StepFusion::motion_reference, as the
  // drift of this step measured it; < 0 when it was not measured (the effect must assume any).
  double motion_since_reference = -1.0;
};

// A named time series column an effect adds to every output frame.
struct Observable {
  std::string name;  // HDF5 path below /observables
  std::string unit;
  std::vector<double> value;  // one frame's value (scalar: size 1, vector: size 3)
};

class Effect {
 public:
  virtual ~Effect() = default;
  virtual std::string name() const = 0;
  // Whether this effect needs the particle-pair neighbour list.
  virtual bool needs_pair_list() const { return false; }
  // After the drift: move boundaries, change radii, ... (dt is the step).
  virtual void advance(State&, double /*dt*/) {}
  // After a neighbour rebuild: rebuild own candidate lists and transfer contact history.
  virtual void on_rebuild(State&, const Workspace&) {}
  // Largest boundary travel since the last rebuild (enters the rebuild criterion).
  virtual double boundary_travel(const State&) const { return 0.0; }
  // Adds this effect's forces and torques to the state's accumulators.
  virtual void add_forces(State&, Workspace&) {}
  // Before the state is looked at from outside the step loop: write back into the state what
  // the effect keeps elsewhere between steps (e.g. contact history in its own order); when the
  // caller may change the state (`may_change`), drop such copies too.
  virtual void sync_state(State&, bool /*may_change*/) {}
  // Whether advance() changes particle radii (radius growth).
  virtual bool changes_radii() const { return false; }
  virtual std::vector<StabilityLimit> stability_limits(const State&) const { return {}; }
  // Potential energy stored by this effect (for conservation checks); 0 if dissipative only.
  virtual double potential_energy(const State&, const Workspace&) const { return 0.0; }
  virtual std::vector<Observable> observables(const State&) const { return {}; }
  // Bytes of per-contact or per-element storage this effect holds (for "absent costs nothing").
  virtual std::size_t allocated_bytes(const State&) const { return 0; }
};

using EffectList = std::vector<std::unique_ptr<Effect>>;

}  // namespace granbeam
