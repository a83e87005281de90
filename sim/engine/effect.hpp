#pragma once
// An effect is one physical contribution a scene asks for (contacts, gravity, walls, ...).
// The engine builds exactly the effects a scene lists and calls nothing else: an absent effect
// costs no branch, no memory and no output. Calls are per step, never per particle or contact.
#include <memory>
#include <string>
#include <vector>

#include "sim/core/state.hpp"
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
  // The particles' max_motion_since the positions and radii of Effect::motion_reference, as the
  // drift of this step measured it; < 0 when it was not measured (the effect must assume any).
  double motion_since_reference = -1.0;
};

// Positions and radii an effect measures its own lists against (see Effect::motion_reference).
struct MotionReference {
  const std::vector<Vec3>* position = nullptr;
  const std::vector<double>* radius = nullptr;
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
  // Whether add_forces can instead set every particle's force and torque to 0.0 + its own
  // contribution (the bits of zeroing them first and adding), which spares the simulation a
  // pass over the particles when this effect is the first. assign_particle_forces(true) asks it
  // to; it is only called for the first effect.
  virtual bool can_assign_particle_forces() const { return false; }
  virtual void assign_particle_forces(bool) {}
  // Whether advance() changes particle radii (radius growth).
  virtual bool changes_radii() const { return false; }
  // Rows [x y z R] of n particles (4 doubles each) that add_forces reads, or nullptr. When no
  // effect changes radii, the simulation's drift writes the new positions and the radii there,
  // in the same pass as the positions themselves, for the first effect that returns rows; that
  // effect then uses them in its next add_forces instead of packing them (a call means "these
  // rows will be filled before your next add_forces").
  virtual double* position_rows(std::size_t /*n*/) { return nullptr; }
  // Reference positions and radii (one per particle) an effect's own lists were built at, or
  // none. When no effect changes radii, the drift measures max_motion_since them in its pass,
  // for the first effect that has one, and leaves it in Workspace::motion_since_reference for
  // that effect's add_forces.
  virtual MotionReference motion_reference() const { return {}; }
  virtual std::vector<StabilityLimit> stability_limits(const State&) const { return {}; }
  // Potential energy stored by this effect (for conservation checks); 0 if dissipative only.
  virtual double potential_energy(const State&, const Workspace&) const { return 0.0; }
  virtual std::vector<Observable> observables(const State&) const { return {}; }
  // Bytes of per-contact or per-element storage this effect holds (for "absent costs nothing").
  virtual std::size_t allocated_bytes(const State&) const { return 0; }
};

using EffectList = std::vector<std::unique_ptr<Effect>>;

}  // namespace granbeam
