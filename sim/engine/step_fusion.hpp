#pragma once
// A capability an effect may have besides Effect: doing part of the step's work inside the
// simulation's own passes over the particles. Only the grain-pair contact effect has it
// (sim/contact/particle_contacts.hpp); the simulation finds the effects that do once, when it
// is built, and asks nothing of the others.
#include <cstddef>
#include <vector>

#include "sim/core/vec3.hpp"

namespace granbeam {

// Positions and radii an effect measures its own lists against (see StepFusion::motion_reference).
struct MotionReference {
  const std::vector<Vec3>* position = nullptr;
  const std::vector<double>* radius = nullptr;
};

class StepFusion {
 public:
  virtual ~StepFusion() = default;
  // Whether add_forces can instead set every particle's force and torque to 0.0 + its own
  // contribution (the bits of zeroing them first and adding), which spares the simulation a
  // pass over the particles when this effect is the first. assign_particle_forces(true) asks it
  // to; it is only called for the first effect.
  virtual bool can_assign_particle_forces() const = 0;
  virtual void assign_particle_forces(bool) = 0;
  // Rows [x y z R] of n particles (4 doubles each) that add_forces reads, or nullptr. When no
  // effect changes radii, the simulation's drift writes the new positions and the radii there,
  // in the same pass as the positions themselves, for the first effect that returns rows; that
  // effect then uses them in its next add_forces instead of packing them (a call means "these
  // rows will be filled before your next add_forces").
  virtual double* position_rows(std::size_t n) = 0;
  // Reference positions and radii (one per particle) an effect's own lists were built at, or
  // none. When no effect changes radii, the drift measures max_motion_since them in its pass,
  // for the first effect that has one, and leaves it in Workspace::motion_since_reference for
  // that effect's add_forces.
  virtual MotionReference motion_reference() const = 0;
};

}  // namespace granbeam
