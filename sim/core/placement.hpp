#pragma once
// Random sequential placement of non-overlapping spheres inside a box (fully inside).
#include <string>

#include "sim/core/particles.hpp"
#include "sim/core/rng.hpp"

namespace granbeam {

struct RandomPlacement {
  std::size_t count = 0;
  Vec3 box_min, box_max;    // m
  double radius_min = 0.0;  // m, radii uniform in [radius_min, radius_max]
  double radius_max = 0.0;
  int material = 0;
  double density = 0.0;               // kg/m^3
  Vec3 velocity;                      // m/s, common velocity
  double random_speed = 0.0;          // m/s, added in a uniformly random direction
  std::size_t max_attempts = 100000;  // per particle
};

// Appends spec.count particles that overlap neither each other nor those already in p.
// Throws InputError (naming `where`) when a particle cannot be placed.
void place_random(ParticleArrays& p, const RandomPlacement& spec, Rng& rng,
                  const std::string& where);

}  // namespace granbeam
