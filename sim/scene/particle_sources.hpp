#pragma once
// The scene's particles (docs/scene-format.md, "particles"): explicit ones, [particles.random]
// generators and [particles.lammps_data] files, or a restored checkpoint's.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/contact/materials.hpp"
#include "sim/core/config.hpp"
#include "sim/core/state.hpp"

namespace granbeam {

// Fills state.particles and state.rng_state (the generators' stream seeded with `seed`), or, with
// `restored`, takes the whole restored state. Relative file paths are resolved against base_dir;
// the files read are appended to read_files. Refuses a scene without particles and a particle
// whose material the config lacks.
void read_particle_sources(const ConfigTable& root, const MaterialTable& mats,
                           const State* restored, std::uint64_t seed, const std::string& base_dir,
                           const std::string& source, State& state,
                           std::vector<std::string>& read_files);

}  // namespace granbeam
