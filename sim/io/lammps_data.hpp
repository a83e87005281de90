#pragma once
// Importer for LAMMPS data files with `atom_style sphere` (the peer benchmark's format):
// after "Atoms # sphere", rows are `id type diameter density x y z [ix iy iz]`; an optional
// "Velocities" section has `id vx vy vz wx wy wz`. Rows are taken in ascending LAMMPS id.
#include <string>
#include <vector>

#include "sim/core/vec3.hpp"

namespace granbeam {

struct LammpsSphere {
  long long id = 0;
  double diameter = 0.0, density = 0.0;
  Vec3 position, velocity, angular_velocity;
};

struct LammpsData {
  std::vector<LammpsSphere> atoms;  // sorted by id
  Vec3 box_lo, box_hi;
};

// Throws InputError naming the file and line on malformed input.
LammpsData read_lammps_data(const std::string& path);

}  // namespace granbeam
