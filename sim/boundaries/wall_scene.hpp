#pragma once
// The scene's [[walls.plane]] and [[walls.cylinder]] (docs/scene-format.md, "walls"), read
// beside the walls they configure.
#include <string>
#include <vector>

#include "sim/boundaries/wall_geometry.hpp"
#include "sim/contact/materials.hpp"
#include "sim/core/config.hpp"
#include "sim/core/state.hpp"

namespace granbeam {

struct SceneWalls {
  std::vector<PlaneSpec> planes;
  std::vector<CylinderSpec> cylinders;
};

// The walls' specs, and their states into state.planes / state.cylinders; with `restored`, the
// states are the checkpoint's (positions, velocities and forces of a moving or servo wall), after
// checking it has as many walls of each kind as the config.
SceneWalls read_walls(const ConfigTable& root, const MaterialTable& mats, State& state,
                      const State* restored, const std::string& source);

// acts_on = "particles" (default) | "membrane" | "both" of one wall.
WallTargets read_wall_targets(const ConfigTable& wall);

// Labels name the walls' output groups: each once, without '/'.
void check_wall_labels(const SceneWalls& walls, const std::string& source);

}  // namespace granbeam
