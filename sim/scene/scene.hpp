#pragma once
// A scene file (docs/scene-format.md) turned into a ready-to-run Simulation: materials,
// particles, walls and exactly the effects the scene lists. The top layer of the engine
// (docs/architecture.md): it calls each module's reader in turn, and nothing below includes it.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/contact/materials.hpp"
#include "sim/core/config.hpp"
#include "sim/engine/simulation.hpp"
#include "sim/scene/run_settings.hpp"

namespace granbeam {

struct Scene {
  std::string source;            // file the scene came from
  std::string resolved_toml;     // the config with overrides applied
  std::string effective_config;  // every value used, defaults included (dotted key = value)
  RunSettings run;
  MaterialTable materials;
  std::vector<std::string> effect_names;
  std::vector<std::string> read_files;  // files the scene itself names and that were read
                                        // (a LAMMPS data file): inputs an output must not replace
  std::unique_ptr<Simulation> simulation;
};

// Builds a scene; `overrides` are `KEY=VALUE` strings applied before checking. Relative file
// paths inside the scene are resolved against base_dir (default: the scene file's folder).
// With `restored`, particles, walls' states, contact history, time, step and RNG come from it
// (exact restart) instead of being generated; the config must describe the same walls.
Scene load_scene_file(const std::string& path, const std::vector<std::string>& overrides = {});
Scene load_scene_text(const std::string& text, const std::string& source,
                      const std::vector<std::string>& overrides = {},
                      const std::string& base_dir = ".", const State* restored = nullptr);
// A scene built in code (the stage executables' scenes, docs/stages.md): read by the same readers,
// its resolved_toml is the table serialized (what --resume parses back).
Scene load_scene_table(toml::table table, const std::string& source,
                       const std::string& base_dir = ".", const State* restored = nullptr);
Scene build_scene(Config& config, const std::string& base_dir, const State* restored = nullptr);

}  // namespace granbeam
