#include "sim/scene/scene.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "sim/boundaries/wall_scene.hpp"
#include "sim/contact/contact_scene.hpp"
#include "sim/core/error.hpp"
#include "sim/effects/effects_scene.hpp"
#include "sim/membrane/membrane_scene.hpp"
#include "sim/scene/contact_effects.hpp"
#include "sim/scene/particle_sources.hpp"

namespace granbeam {

namespace {

// Each module reads its own tables, in this order (a later reader uses what an earlier one made:
// materials name the particles' and walls' materials, the particles size the membrane's default
// edge and the neighbour skin). The effects are added in the order their forces are summed.
Scene read_scene(Config& config, const std::string& base_dir, const State* restored) {
  Scene scene;
  scene.source = config.source();
  const std::string& source = scene.source;
  ConfigTable root = config.root();

  ContactTimeStepPolicy policy;
  scene.run = read_run_settings(root, source, policy);
  scene.materials = read_materials(root, source);
  const MaterialTable& mats = scene.materials;
  State state;
  read_particle_sources(root, mats, restored, scene.run.seed, base_dir, source, state,
                        scene.read_files);
  SceneWalls walls = read_walls(root, mats, state, restored, source);
  const std::optional<MembraneSettings> membrane = read_membrane(root, mats, state);
  finish_wall_targets(walls.planes, walls.cylinders, membrane, source);
  check_wall_labels(walls, source);
  const double skin = read_neighbor_skin(root, state.particles);

  // Effects: exactly those the scene lists.
  EffectList effects;
  const auto eff = root.table("effects");
  const auto contacts = eff ? eff->table("contacts") : std::nullopt;
  if (!contacts && (!walls.planes.empty() || !walls.cylinders.empty()))
    throw InputError(
        fmt::format("{}: walls need [effects.contacts] to choose the contact law", source));
  if (contacts)
    add_contact_effects(effects, state, mats, read_contact_settings(*contacts, *eff, mats, policy),
                        std::move(walls), skin, membrane);
  if (eff) add_listed_effects(*eff, EffectContext{mats, state}, effects);
  if (membrane) add_membrane_effects(effects, *membrane);
  // [stage]: written by the stage executables (docs/stages.md) for their own resume logic.
  root.skip("stage");
  for (const auto& e : effects) scene.effect_names.push_back(e->name());

  config.check();
  scene.resolved_toml = config.text();
  scene.effective_config = config.effective_text();
  scene.simulation = std::make_unique<Simulation>(std::move(state), std::move(effects), skin);
  return scene;
}

}  // namespace

Scene build_scene(Config& config, const std::string& base_dir, const State* restored) {
  try {
    return read_scene(config, base_dir, restored);
  } catch (const ConfigProblemsError&) {
    throw;
  } catch (const InputError& e) {
    // A check that stopped the reading may be a typo's consequence: name the typo first.
    config.rethrow_with_typos(e);
  }
}

Scene load_scene_text(const std::string& text, const std::string& source,
                      const std::vector<std::string>& overrides, const std::string& base_dir,
                      const State* restored) {
  Config c = Config::from_string(text, source);
  for (const std::string& o : overrides) c.set(o);
  return build_scene(c, base_dir, restored);
}

Scene load_scene_table(toml::table table, const std::string& source, const std::string& base_dir,
                       const State* restored) {
  Config c = Config::from_table(std::move(table), source);
  return build_scene(c, base_dir, restored);
}

Scene load_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  Config c = Config::from_file(path);
  for (const std::string& o : overrides) c.set(o);
  std::string base = std::filesystem::path(path).parent_path().string();
  return build_scene(c, base.empty() ? "." : base);
}

}  // namespace granbeam
