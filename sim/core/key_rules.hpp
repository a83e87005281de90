#pragma once
// The one plausible range of each quantity that the beam config (docs/beam-format.md) and the
// scene (docs/scene-format.md) both read: the beam config checks its key against the rule the
// scene reader applies to the key it becomes, so that a value is refused (or accepted) alike
// through either format, with the same message, and a beam value never passes its own check to
// be refused later under a scene key the user did not write. Where the two readers had different
// bounds, the rule is the wider one (nothing accepted before is refused) unless its comment says
// otherwise; docs/beam-format.md, "Keys shared with the scene", lists the keys.
#include "sim/core/config.hpp"

namespace granbeam::rules {

// Diamond, the stiffest solid, has about 1.1e12 Pa: 1e13 leaves room for stiff tools and
// idealised walls (the beam config capped grains and the membrane at 1e12, the scene's
// materials at 1e13).
inline constexpr KeyRule kYoungsModulus{1.0e3, 1.0e13, "Pa"};
inline constexpr KeyRule kPoissonRatio{-0.99, 0.4999, "-"};
inline constexpr KeyRule kDissipationA{0.0, 1.0e-2, "s"};
inline constexpr KeyRule kDensity{1.0, 1.0e5, "kg/m^3"};
inline constexpr KeyRule kFriction{0.0, 10.0, "-"};
inline constexpr KeyRule kTangentialDamping{0.0, 10.0, "-"};
inline constexpr KeyRule kTangentialStiffnessFactor{0.0, 100.0, "-"};
// Grain radii (the beam's radius_min, radius_max, mean_radius; the scene's particle radii).
inline constexpr KeyRule kGrainRadius{1.0e-7, 1.0, "m"};

// The membrane ([membrane] in both formats).
inline constexpr KeyRule kMembraneThickness{1.0e-6, 0.1, "m"};
inline constexpr KeyRule kMembraneEdgeLength{1.0e-5, 1.0, "m"};
inline constexpr KeyRule kMembraneDamping{0.0, 10.0, "-"};
inline constexpr KeyRule kVertexRadius{1.0e-7, 0.1, "m"};

// Background damping (the beam's damping_rate of each stage; 0 there: the automatic rate).
inline constexpr KeyRule kDampingRate{0.0, 1.0e9, "1/s"};
// Ramps of the confining pressure and of the rods' velocity.
inline constexpr KeyRule kRampTime{0.0, 1.0e6, "s"};
// Cylinders (the beam's rods).
inline constexpr KeyRule kCylinderRadius{1.0e-6, 1.0e3, "m"};

// [run]
inline constexpr KeyRule kDtFactor{1.0e-6, 1.0, "-"};
inline constexpr KeyRule kOutputInterval{0.0, 1.0e6, "s"};

// The defaults of the membrane's keys, the same in the scene's [membrane] and the beam config's
// (docs/physics.md, "Membrane"). The grains' are the Material defaults (sim/contact/materials.hpp).
struct MembraneDefaults {
  double thickness = 3.0e-4;      // m
  double youngs_modulus = 1.0e7;  // Pa
  double density = 2000.0;        // kg/m^3
  double damping = 0.15;          // gamma_m
  double vertex_radius = 3.0e-4;  // m
};

}  // namespace granbeam::rules
