#pragma once
// Translators from a beam config (and the previous stage's final state) to the granbeam scene
// that runs one stage (docs/stages.md), as TOML tables read by the scene readers themselves
// (load_scene_table). The table serialized is stored in the stage's output, so --resume rebuilds
// exactly the same scene through the engine's checkpoint mechanism. Its [stage.sources] names
// the beam keys each derived scene value came from.
#include <cstdint>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "sim/core/state.hpp"
#include "sim/stages/beam_config.hpp"

namespace granbeam {

// What a stage records in the scene's [stage] table for its own resume logic.
// The phases of the three stages: prepare grows the grains, then relaxes them (its output is
// "prepare"); bend relaxes the jammed beam on its supports, then loads it.
enum class StagePhase { PrepareGrow, Prepare, Jam, BendRelax, Bend };

struct StageInfo {
  std::string name;  // the phase's name in the scene's [stage]: prepare.grow | prepare | jam |
                     // bend.relax | bend
  StagePhase phase = StagePhase::Prepare;
  std::string beam_config;  // the beam TOML text
  std::string beam_source;  // its file name
  std::int64_t start_step = 0;
  double duration = 0.0;  // s, longest the stage may run
  std::int64_t end_step(double dt) const;
};
StageInfo read_stage_info(const std::string& scene_text, const std::string& source);
StageInfo read_stage_info(const toml::table& scene, const std::string& source);

// Hertz contact time of two of the smallest initial grains at 1 m/s (docs/physics.md, "Time step").
double grain_contact_time(const BeamConfig& b);
double prepare_growth_rate(const BeamConfig& b);  // g = growth_factor / t_c

toml::table prepare_grow_scene(const BeamConfig& b);
// Relaxation at fixed radii; `state` (the grown packing) gets radii scaled to phi_init exactly.
toml::table prepare_relax_scene(const BeamConfig& b, State& state, std::int64_t start_step);
// Mold servos + pressure ramp; starts at the packing's time.
toml::table jam_scene(const BeamConfig& b, const State& packing);
// Bending, first phase: removes the mold and fixes the supports in `state` (the jammed beam);
// no rods. Runs until the beam is quasi-static on its supports (docs/stages.md, "bend").
toml::table bend_relax_scene(const BeamConfig& b, State& state);
// Bending, loading: L', h', d' and the deflection reference from `state` (the relaxed beam),
// the rods placed touching its top surface and moving down.
toml::table bend_scene(const BeamConfig& b, State& state);

// Membrane vertices of the original cuboid mesh on the bottom face selected by x ranges.
std::vector<std::uint32_t> bottom_vertices(const BeamConfig& b, double x_from, double x_to);

}  // namespace granbeam
