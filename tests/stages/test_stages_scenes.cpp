// The stage scenes as TOML tables (issue 21): one rule per key the beam config and the scene
// share, the beam keys named in the stored scene, and the text stored by the former string
// scenes still building the same scene.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "sim/core/config.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/scene/scene.hpp"
#include "sim/stages/beam_config.hpp"
#include "sim/stages/stage_scenes.hpp"
#include "tests/cli.hpp"
#include "tests/stages/stage_fixture.hpp"

using namespace granbeam;
using namespace granbeam::test_support;
using namespace granbeam::stage_test;

namespace {

std::string text_of(const toml::table& t) {
  std::ostringstream os;
  os << t;
  return os.str();
}

// What a refusal says about `key` (the rest of its line after "key '<key>': "), "" if it names
// no such key.
std::string complaint(const std::string& message, const std::string& key) {
  const std::string tag = "key '" + key + "': ";
  const auto at = message.find(tag);
  if (at == std::string::npos) return "";
  const auto end = message.find('\n', at);
  return message.substr(at + tag.size(), end == std::string::npos ? end : end - at - tag.size());
}

// The refusal of the smoke beam with `from` replaced by `to` ("" if accepted).
std::string beam_error(const std::string& from, const std::string& to) {
  std::string text = smoke_text();
  const auto at = text.find(from);
  if (at == std::string::npos) return "smoke config lacks " + from;
  text.replace(at, from.size(), to);
  try {
    read_beam_config_text(text, "b.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The refusal of the smoke beam's prepare.grow scene with `set` applied ("" if it builds).
std::string scene_error(const std::string& set) {
  try {
    load_scene_text(text_of(prepare_grow_scene(smoke_config())), "s.toml", {set});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The nodes a [stage.sources] key names: a key of an array of tables stands for every element.
void resolve(const toml::node& n, const std::vector<std::string>& parts, std::size_t i,
             std::vector<const toml::node*>& out) {
  if (i == parts.size()) {
    out.push_back(&n);
    return;
  }
  if (const toml::table* t = n.as_table()) {
    if (const toml::node* c = t->get(parts[i])) resolve(*c, parts, i + 1, out);
  } else if (const toml::array* a = n.as_array()) {
    const bool index = parts[i].find_first_not_of("0123456789") == std::string::npos;
    if (index && std::stoul(parts[i]) < a->size())
      resolve(*a->get(std::stoul(parts[i])), parts, i + 1, out);
    else if (!index)
      for (const toml::node& e : *a) resolve(e, parts, i, out);
  }
}

}  // namespace

TEST(SharedKeys, MembraneYoungsModulusAboveItsRule_IsRefusedWithOneMessage_ByBeamAndScene) {
  const std::string beam = complaint(
      beam_error("[membrane]\n", "[membrane]\nyoungs_modulus = 2e13\n"), "membrane.youngs_modulus");
  const std::string scene =
      complaint(scene_error("membrane.youngs_modulus=2e13"), "membrane.youngs_modulus");
  EXPECT_NE(beam, "");
  EXPECT_EQ(beam, scene);
  EXPECT_NE(beam.find("[1000, 1e+13] Pa"), std::string::npos) << beam;
  // The material of the same beam key had the same rule already.
  EXPECT_EQ(complaint(scene_error("materials.membrane.youngs_modulus=2e13"),
                      "materials.membrane.youngs_modulus"),
            beam);
}

TEST(SharedKeys, YoungsModulusOf5e12_IsAcceptedByBeamAndScene) {
  // Refused by the beam config and the scene's [membrane] before (1e12), accepted by the
  // scene's materials (1e13): one rule now, the wider one.
  EXPECT_EQ(beam_error("[membrane]\n", "[membrane]\nyoungs_modulus = 5e12\n"), "");
  EXPECT_EQ(beam_error("youngs_modulus = 1.0e8", "youngs_modulus = 5e12"), "");
  EXPECT_EQ(scene_error("membrane.youngs_modulus=5e12"), "");
}

TEST(SharedKeys, EdgeLengthBelowItsRule_IsRefusedWithOneMessage_ByBeamAndScene) {
  // The beam config took 5e-6 m (its range was [0, 1]); its scene then refused it under a key
  // of the scene. Now the beam config refuses it itself, as the scene does.
  const std::string beam = complaint(beam_error("[membrane]\n", "[membrane]\nedge_length = 5e-6\n"),
                                     "membrane.edge_length");
  const std::string scene =
      complaint(scene_error("membrane.edge_length=5e-6"), "membrane.edge_length");
  EXPECT_NE(beam, "");
  EXPECT_EQ(beam, scene);
  EXPECT_NE(beam.find("[1e-05, 1] m"), std::string::npos) << beam;
  // 0 stays the beam's default (the final mean grain radius), not a refused value.
  EXPECT_EQ(beam_error("[membrane]\n", "[membrane]\nedge_length = 0\n"), "");
}

TEST(SharedKeys, EdgeLengthAboveHalfTheBox_IsRefusedWithOneMessage_ByBeamAndScene) {
  // The smoke beam's smallest side is its height: an edge of 0.8 of it.
  const BeamConfig b = smoke_config();
  const double edge = 0.8 * std::min({b.length, b.height, b.depth});
  const std::string beam =
      complaint(beam_error("[membrane]\n", fmt::format("[membrane]\nedge_length = {}\n", edge)),
                "membrane.edge_length");
  const std::string scene =
      complaint(scene_error(fmt::format("membrane.edge_length={}", edge)), "membrane.edge_length");
  EXPECT_NE(beam.find("exceeds half the membrane box's smallest side"), std::string::npos) << beam;
  EXPECT_EQ(beam, scene);
}

TEST(StoredScene, BendOutput_NamesSpeedUpAndRodSpeedAsSourcesOfTheRodVelocity) {
  const LoadedCheckpoint cp = read_checkpoint((smoke_outputs() / "bending.h5").string());
  const toml::table t = toml::parse(cp.config_toml);
  const BeamConfig b = smoke_config();
  const std::string how = t["stage"]["sources"]["walls.cylinder.velocity"].value_or(std::string());
  EXPECT_NE(how.find("bend.speed_up"), std::string::npos) << how;
  EXPECT_NE(how.find("bend.rod_speed"), std::string::npos) << how;
  EXPECT_EQ(t["stage"]["beam"]["bend.speed_up"].value_or(-1.0), b.speed_up);
  EXPECT_EQ(t["stage"]["beam"]["bend.rod_speed"].value_or(-1.0), b.rod_speed);
  const toml::array* rods = t["walls"]["cylinder"].as_array();
  ASSERT_TRUE(rods && rods->size() == 2);
  for (const toml::node& rod : *rods)
    EXPECT_EQ((*rod.as_table())["velocity"][2].value_or(0.0), -b.rod_speed * b.speed_up);
}

TEST(StoredScene, EverySourceOfEveryStage_NamesKeysTheSceneHas) {
  // The stored scene of each stage output (bend: its loading phase) and the scenes of the first
  // phases: a source whose scene key is misspelt or gone would name nothing.
  std::vector<std::pair<std::string, std::string>> scenes;
  for (const char* f : {"packing.h5", "jammed.h5", "bending.h5"})
    scenes.emplace_back(f, read_checkpoint((smoke_outputs() / f).string()).config_toml);
  const BeamConfig b = smoke_config();
  State jammed = read_checkpoint((smoke_outputs() / "jammed.h5").string()).state;
  scenes.emplace_back("prepare.grow", text_of(prepare_grow_scene(b)));
  scenes.emplace_back("bend.relax", text_of(bend_relax_scene(b, jammed)));
  for (const auto& [name, text] : scenes) {
    const toml::table t = toml::parse(text);
    const toml::table* sources = t["stage"]["sources"].as_table();
    ASSERT_TRUE(sources) << name;
    EXPECT_GT(sources->size(), 20u) << name;
    for (const auto& [key, how] : *sources) {
      std::vector<const toml::node*> nodes;
      resolve(t, split_dotted(std::string(key.str())), 0, nodes);
      EXPECT_FALSE(nodes.empty()) << name << ": " << key.str() << " names no scene key";
      // Each says how the value was derived.
      const std::string text_how = how.value_or(std::string());
      EXPECT_FALSE(text_how.empty()) << name << ": " << key.str();
    }
    for (const char* k : {"materials.grain.youngs_modulus", "membrane.edge_length"})
      EXPECT_TRUE(sources->contains(k)) << name << " lacks " << k;
  }
}

TEST(StoredScene, TextOfTheFormerStringScenes_BuildsTheSameSceneAsTodaysTable) {
  // /parameters/config_toml of a prepare --until checkpoint written by the binaries of a919c98
  // (fmt-formatted strings, whole numbers as TOML integers, no [stage.sources]): what --resume of
  // such a file reads. It must build what today's table builds from the same beam.
  std::ifstream in(fs::path(GRANBEAM_SOURCE_DIR) / "tests/data/former_prepare_grow_scene.toml");
  const std::string former((std::istreambuf_iterator<char>(in)), {});
  ASSERT_FALSE(former.empty());
  const StageInfo info = read_stage_info(former, "former");
  const BeamConfig b = read_beam_config_text(info.beam_config, info.beam_source);
  Scene old_scene = load_scene_text(former, "former");
  Scene new_scene = load_scene_table(prepare_grow_scene(b), "today");
  EXPECT_EQ(old_scene.effective_config, new_scene.effective_config);
  EXPECT_EQ(old_scene.effect_names, new_scene.effect_names);
  EXPECT_EQ(state_difference(old_scene.simulation->state(), new_scene.simulation->state()), "");
  EXPECT_NE(old_scene.resolved_toml, new_scene.resolved_toml);  // the sources are new
}
