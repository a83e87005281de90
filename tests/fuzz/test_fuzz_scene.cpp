// Fuzz family "scene" and "beam": every key the readers know, given an out-of-range value, is
// refused naming it. The keys are those the readers themselves ask for (ConfigKeyRecorder, with
// the readers run in this process): the beam reader on the fuzz beam, the scene reader on the
// membrane scene, on the stage scenes of the fuzz beam (prepare's growth and relaxation, jam,
// bend's relaxation and loading) and on a scene of the remaining inputs (explicit particles, a
// LAMMPS file, gravity, a fixed membrane region, a moving plane, a finite cylinder, [bench]).
// Plus the inputs that ran with nonsense before (vanishing radii, a spin of 1e300 rad/s, a
// fractional vertex index, LAMMPS files with absurd diameters or repeated ids, a membrane of
// millions of vertices).
#include <functional>
#include <regex>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "sim/core/config.hpp"
#include "sim/scene/scene.hpp"
#include "sim/stages/beam_config.hpp"
#include "sim/stages/stage_scenes.hpp"
#include "tests/fuzz/fixtures.hpp"

using namespace granbeam;
using namespace granbeam::fuzz;

namespace {

// Values no reader may accept, whatever the key's type and range: a number where a string,
// boolean, array or table is expected, and outside every range otherwise.
const std::vector<std::string> kBadValues = {"nan", "inf", "-inf", "1e300", "-1e300"};

using KeyUses = std::map<std::string, ConfigKeyUse>;

std::string effective_config(const fs::path& file) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  return h5::read_string_dataset(f, "/parameters/config_effective");
}

// The keys `read` asks for (it must succeed: the input is a valid one).
KeyUses recorded_keys(const std::function<void()>& read, const std::string& what) {
  ConfigKeyRecorder rec;
  try {
    read();
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << " does not read: " << e.what();
  }
  return rec.keys();
}

// walls.plane.3.point -> walls.plane.#.point: one pattern per reader key, whatever the element.
std::string pattern(const std::string& key) {
  static const std::regex index(R"((^|\.)[0-9]+(\.|$))");
  std::string p = key, prev;
  while (p != prev) {
    prev = p;
    p = std::regex_replace(p, index, "$1#$2");
  }
  return p;
}

// `text` with `key` (dotted) set to the bare TOML `value`, tables created as needed.
std::string with_value(const std::string& text, const std::string& key, const std::string& value) {
  toml::table t = toml::parse(text);
  const std::vector<std::string> parts = split_dotted(key);
  toml::table* cur = &t;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!cur->contains(parts[i])) cur->insert(parts[i], toml::table{});
    cur = (*cur)[parts[i]].as_table();
    if (!cur) throw std::runtime_error(key + ": not a table path");
  }
  cur->insert_or_assign(parts.back(), toml::value<std::string>("FUZZVALUE"));
  std::ostringstream os;
  os << t;
  std::string out = os.str();
  // The marker string (with its quotes) becomes the bare value: nan, inf, 1e300, ...
  const std::size_t at = out.find("FUZZVALUE");
  if (at == std::string::npos || at == 0) throw std::runtime_error(key + ": marker string lost");
  return out.replace(at - 1, 11, value);
}

// A scene the scene readers were run on, and the keys they asked for.
struct Source {
  std::string file;     // named in every refusal
  std::string command;  // granbeam-run on it, without --set
  KeyUses keys;
};

// Every key the scene readers know, one per pattern (walls.plane.#.point), each with the scene
// it is fuzzed on: the first scene that holds it, else the first that asks for it. The scenes
// are written to d. `switches`: keys only tested for presence and absent everywhere.
struct SceneKeys {
  std::vector<Source> sources;
  std::map<std::string, std::pair<const Source*, std::string>> chosen;
  std::set<std::string> switches;
};

void collect_scene_keys(const fs::path& d, SceneKeys& out) {
  std::vector<Source>& sources = out.sources;
  std::map<std::string, std::pair<const Source*, std::string>>& chosen = out.chosen;
  std::set<std::string>& switches = out.switches;
  // The stage scenes of the fuzz beam, each with the grains of prepare's growth (the stages
  // give them from the previous stage's state), so that granbeam-run builds them alone.
  const BeamConfig b = read_beam_config_file(kTinyBeam);
  LoadedCheckpoint packing = read_checkpoint((fixtures() / "packing.h5").string());
  State jammed = read_checkpoint((fixtures() / "jammed.h5").string()).state;
  const toml::table grow = prepare_grow_scene(b);
  auto text_of = [&](toml::table t) {
    t.insert_or_assign("particles", *grow["particles"].as_table());
    std::ostringstream os;
    os << t;
    return os.str();
  };
  std::vector<std::pair<std::string, std::string>> texts = {{"grow.toml", text_of(grow)}};
  {
    State s = packing.state;
    texts.emplace_back("relax.toml", text_of(prepare_relax_scene(b, s, packing.state.step)));
  }
  texts.emplace_back("jam.toml", text_of(jam_scene(b, packing.state)));
  texts.emplace_back("bend_relax.toml", text_of(bend_relax_scene(b, jammed)));
  texts.emplace_back("bend.toml", text_of(bend_scene(b, jammed)));
  // The inputs no stage scene has.
  write_bytes(d / "ok.data",
              "LAMMPS data\n\n1 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\n"
              "Atoms # sphere\n\n1 1 0.002 2000 0.2 0.2 0.5\n");
  texts.emplace_back("extras.toml", R"([run]
duration = 1e-4
[bench]
warmup_steps = 1
timed_steps = 1
[materials.grain]
[effects.contacts]
[effects.gravity]
acceleration = [0.0, 0.0, -9.81]
[[particles]]
material = "grain"
radius = 1e-3
position = [0.5, 0.5, 0.5]
velocity = [0.0, 0.0, 0.0]
angular_velocity = [0.0, 0.0, 0.0]
[[particles]]
[particles.lammps_data]
material = "grain"
file = "ok.data"
[membrane]
centre = [0.5, 0.5, 0.5]
size = [0.4, 0.4, 0.4]
edge_length = 0.1
material = "grain"
[[membrane.fixed]]
box_min = [0.0, 0.0, 0.0]
box_max = [1.0, 1.0, 0.31]
[[walls.plane]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
velocity = [0.0, 0.0, 1e-3]
material = "grain"
[[walls.cylinder]]
point = [0.5, 0.5, 0.9]
axis = [0.0, 1.0, 0.0]
radius = 0.01
length = 0.1
side = "outside"
material = "grain"
)");
  sources.push_back(
      {"membrane_jamming.toml", scene_run("--out prev.h5"),
       recorded_keys(
           [] {
             load_scene_file(kScene, {"run.duration=2e-3", "run.output_interval=2.5e-4"});
           },
           kScene)});
  for (const auto& [name, text] : texts) {
    write_bytes(d / name, text);
    const std::string path = (d / name).string();
    sources.push_back(
        {name, exe("granbeam-run") + " --log-level warn --config " + name + " --out prev.h5",
         recorded_keys([&] { load_scene_file(path); }, name)});
  }
  // One key per reader key (pattern), fuzzed on the first scene that holds it, else the first
  // that asks for it; [stage] is skipped by the reader (the stages' own record).
  for (const Source& src : sources)
    for (const auto& [key, use] : src.keys) {
      if (use.kind == "skip") continue;
      // A key only tested for presence, and absent: a switch whose table needs other keys.
      if (use.kind == "query" && !use.present) {
        switches.insert(key);
        continue;
      }
      auto it = chosen.find(pattern(key));
      if (it == chosen.end())
        chosen.emplace(pattern(key), std::make_pair(&src, key));
      else if (use.present && !it->second.first->keys.at(it->second.second).present)
        it->second = {&src, key};
    }
}

// The keys the beam reader asks for, on the fuzz beam (in `beam`) with each optional table it
// asks for and misses added (empty) until it asks for nothing new: then every key it reads is
// known.
KeyUses beam_reader_keys(std::string& beam) {
  beam = read_bytes(kTinyBeam);
  KeyUses keys;
  for (int round = 0; round < 10; ++round) {
    keys = recorded_keys([&] { read_beam_config_text(beam, "tiny_beam.toml"); }, "tiny_beam.toml");
    bool added = false;
    for (const auto& [key, use] : keys)
      if (use.kind == "table" && !use.present) {
        beam += "\n[" + key + "]\n";
        added = true;
      }
    if (!added) break;
  }
  return keys;
}

// A reader's key as its format doc names it: table path and key, indices dropped
// (walls.plane.#.servo.gain -> walls.plane.servo.gain), material names as NAME.
std::string doc_name(const std::string& pattern_key) {
  std::vector<std::string> parts;
  for (const std::string& part : split_dotted(pattern_key))
    if (part != "#") parts.push_back(part);
  if (parts.size() > 2 && parts[0] == "materials") parts[1] = "NAME";
  std::string out;
  for (const std::string& part : parts) out += (out.empty() ? "" : ".") + part;
  return out;
}

// The keys a format doc lists, as "<table>.<key>": every backticked name in the first cell of a
// table row ("| `length`, `height` | ..."), for each table the section's heading names in
// backticks ("### `[[walls.plane]]`", "### Explicit particle (`[[particles]]` element or
// `[particles]`)"); the heading "Membrane" names [membrane].
std::set<std::string> documented_keys(const std::string& doc) {
  static const std::regex table_name(R"(`\[\[?([A-Za-z_.]+)\]\]?`)"), code(R"(`([A-Za-z_0-9]+)`)");
  std::set<std::string> out, tables;
  std::istringstream lines(doc);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("#", 0) == 0) {
      tables.clear();
      for (std::sregex_iterator m(line.begin(), line.end(), table_name), e; m != e; ++m)
        tables.insert((*m)[1]);
      if (line == "## Membrane") tables.insert("membrane");
    } else if (line.rfind("| `", 0) == 0) {
      const std::string cell = line.substr(1, line.find('|', 1) - 1);
      for (std::sregex_iterator m(cell.begin(), cell.end(), code), e; m != e; ++m)
        for (const std::string& t : tables) out.insert(t + "." + std::string((*m)[1]));
    }
  }
  return out;
}

// The keys among `keys` as their doc names them: the value keys only (not tables, skips or
// presence tests), or all.
std::set<std::string> doc_names(const std::vector<std::pair<std::string, std::string>>& keys,
                                bool values_only) {
  std::set<std::string> out;
  for (const auto& [key, kind] : keys)
    if (!values_only ||
        (kind != "table" && kind != "table_array" && kind != "skip" && kind != "query"))
      out.insert(doc_name(pattern(key)));
  return out;
}

}  // namespace

TEST(FuzzScene, EveryKeyOfTheSceneReaders_WithAnOutOfRangeValue_IsRefusedNamingTheKey) {
  const fs::path d = case_dir("scene_keys");
  write_bytes(d / "prev.h5", "previous output\n");
  SceneKeys k;
  collect_scene_keys(d, k);
  const auto& chosen = k.chosen;
  const auto& switches = k.switches;
  // The keys the membrane scene's effective config lists (the former source) are all among them.
  {
    std::istringstream lines(effective_config(fixtures() / "run.h5"));
    for (std::string line; std::getline(lines, line);)
      if (const std::size_t eq = line.find(" = "); eq != std::string::npos) {
        EXPECT_TRUE(chosen.count(pattern(line.substr(0, eq)))) << line;
      }
  }
  for (const char* k :
       {"walls.cylinder.#.velocity_ramp_time", "walls.cylinder.#.velocity_ramp_start",
        "particles.#.lammps_data.file", "effects.beam_monitor.deflection_vertices",
        "walls.plane.#.servo.gain", "bench.timed_steps", "membrane.fixed.#.box_max"})
    EXPECT_TRUE(chosen.count(k)) << k;
  EXPECT_GT(chosen.size(), 140u);
  // The presence tests no scene answers with the key present: only `position` of a plain
  // [particles] table (the same reader fuzzes it as particles.#.position). Another one needs a
  // scene above that holds it.
  for (const std::string& k : switches)
    if (!chosen.count(pattern(k))) {
      EXPECT_EQ(k, "particles.position") << "not fuzzed";
    }
  std::mt19937 rng(kSeed);
  for (const auto& [p, where] : chosen) {
    const auto& [src, key] = where;
    const std::string value = kBadValues[rng() % kBadValues.size()];
    expect_clean_failure(d, src->command + " --set " + key + "=" + value, 2, {src->file, key},
                         src->file + ": " + key + " = " + value);
  }
  fs::remove_all(d);
}

TEST(FuzzScene, EveryKeyOfTheBeamReaders_WithAnOutOfRangeValue_IsRefusedNamingTheKey) {
  std::string beam;
  const KeyUses keys = beam_reader_keys(beam);
  for (const char* k : {"bend.loading_ramp_time", "bend.rod_positions", "bend.cyclic_epsilon",
                        "tools.youngs_modulus", "grains.count", "run.output_interval"})
    EXPECT_TRUE(keys.count(k)) << k;
  EXPECT_GT(keys.size(), 60u);
  const fs::path d = case_dir("beam_keys");
  write_bytes(d / "prev.h5", "previous output\n");
  std::mt19937 rng(kSeed + 1);
  // granbeam-prepare reads the whole beam file (every stage's keys) before anything else.
  for (const auto& [key, use] : keys) {
    const std::string value = kBadValues[rng() % kBadValues.size()];
    write_bytes(d / "b.toml", with_value(beam, key, value));
    expect_clean_failure(d, stage("prepare", "--config b.toml --out prev.h5"), 2, {"b.toml", key},
                         key + " (" + use.kind + ") = " + value);
  }
  fs::remove_all(d);
}

TEST(FuzzScene, NonsenseThatRanBefore_IsRefusedNamingTheKeyOrFile) {
  const fs::path d = case_dir("scene_cases");
  write_bytes(d / "prev.h5", "previous output\n");
  // A LAMMPS data file (atom_style sphere) with one bad line each.
  auto lammps = [&](const std::string& name, const std::string& atoms) {
    write_bytes(d / name,
                "LAMMPS data\n\n2 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n"
                "0 1 zlo zhi\n\nAtoms # sphere\n\n" +
                    atoms);
  };
  lammps("huge.data", "1 1 1e300 2000 0.5 0.5 0.5\n2 1 0.002 2000 0.1 0.1 0.1\n");
  lammps("twice.data", "1 1 0.002 2000 0.5 0.5 0.5\n1 1 0.002 2000 0.1 0.1 0.1\n");
  const std::string lammps_scene =
      "[run]\nduration = 1e-4\n[materials.grain]\n[effects.contacts]\n"
      "[particles.lammps_data]\nmaterial = \"grain\"\nfile = \"";
  write_bytes(d / "huge.toml", lammps_scene + "huge.data\"\n");
  write_bytes(d / "twice.toml", lammps_scene + "twice.data\"\n");
  write_bytes(d / "spin.toml",
              "[run]\nduration = 1e-4\n[materials.grain]\n[effects.contacts]\n[[particles]]\n"
              "material = \"grain\"\nradius = 1e-3\nposition = [0, 0, 0]\n"
              "angular_velocity = [1e300, 0, 0]\n");
  const std::string run = exe("granbeam-run") + " --log-level warn";
  struct Case {
    std::string args;
    std::vector<std::string> culprits;
  };
  const std::vector<Case> cases = {
      {"--config " + kScene + " --set particles.0.random.radius=[1e-300,1e-300]", {"radius"}},
      {"--config huge.toml", {"huge.data", "diameter"}},
      {"--config twice.toml", {"twice.data", "twice"}},
      {"--config spin.toml", {"spin.toml", "particle id 0", "spins"}},
      {"--config " + kScene + " --set membrane.edge_length=1e-5 --set run.duration=1e-4",
       {"edge_length", "needs an estimated"}},
  };
  // (The membrane's estimate against a stated limit: the default, the available memory, differs
  // between machines.)
  for (const Case& c : cases)
    expect_clean_failure(d, "env GRANBEAM_MEMORY_LIMIT=4G " + run + " " + c.args + " --out prev.h5",
                         2, c.culprits, c.args);
  // The beam monitor's deflection vertices must be whole vertex indices (a stage scene key).
  expect_clean_failure(d,
                       run + " --config " + kScene +
                           " --set effects.beam_monitor.material=grain --set "
                           "effects.beam_monitor.deflection_vertex_count=1"
                           " --set effects.beam_monitor.deflection_vertices=[1.5] --out prev.h5",
                       2, {"deflection_vertices", "1.5"}, "deflection_vertices = [1.5]");
  fs::remove_all(d);
}

TEST(FuzzScene, MembraneOfMillionsOfVertices_IsRefusedWithItsEstimateBeforeBuildingIt) {
  const fs::path d = case_dir("membrane_memory");
  write_bytes(d / "prev.h5", "previous output\n");
  std::string beam = read_bytes(kTinyBeam);
  beam.replace(beam.find("[membrane]\n"), 11, "[membrane]\nedge_length = 1e-5\n");
  write_bytes(d / "b.toml", beam);
  const auto t0 = std::chrono::steady_clock::now();
  // The tiny beam with edge_length = 1e-5: 2e7 vertices, about 40 GB, against a limit of 4 GB.
  expect_clean_failure(
      d, "env GRANBEAM_MEMORY_LIMIT=4G " + stage("prepare", "--config b.toml --out prev.h5"), 2,
      {"edge_length", "vertices", "needs an estimated", "GB", "GRANBEAM_MEMORY_LIMIT"},
      "edge 1e-5");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
  // The default limit is the machine's available memory: a 10 m beam exceeds any machine.
  beam.replace(beam.find("length = 0.03"), 13, "length = 10.0");
  beam.replace(beam.find("height = 0.012"), 14, "height = 1.0");
  beam.replace(beam.find("depth = 0.012"), 13, "depth = 1.0");
  write_bytes(d / "b.toml", beam);
  expect_clean_failure(
      d, "env -u GRANBEAM_MEMORY_LIMIT " + stage("prepare", "--config b.toml --out prev.h5"), 2,
      {"b.toml", "needs an estimated", "available memory"}, "10 m beam");
  // A small stated limit refuses the fuzz scene itself; a malformed one is named.
  expect_clean_failure(d, "env GRANBEAM_MEMORY_LIMIT=64K " + scene_run("--out prev.h5"), 2,
                       {"needs an estimated", "GRANBEAM_MEMORY_LIMIT"}, "64K limit");
  expect_clean_failure(d, "env GRANBEAM_MEMORY_LIMIT=lots " + scene_run("--out prev.h5"), 2,
                       {"GRANBEAM_MEMORY_LIMIT"}, "bad limit");
  fs::remove_all(d);
}

TEST(FormatDocs, EveryKeyTheReadersAskFor_IsInItsTableInTheFormatDoc_AndNoOther) {
  // docs/scene-format.md and docs/beam-format.md against the keys the readers themselves ask
  // for (the fuzz suite's record): a value key added to a reader without its doc row, or a doc
  // row whose key or sub-table no reader asks for (even only for its presence), fails.
  const fs::path d = case_dir("doc_keys");
  SceneKeys k;
  collect_scene_keys(d, k);
  std::vector<std::pair<std::string, std::string>> scene, beam;
  for (const Source& src : k.sources)
    for (const auto& [key, use] : src.keys) scene.emplace_back(key, use.kind);
  std::string text;
  for (const auto& [key, use] : beam_reader_keys(text)) beam.emplace_back(key, use.kind);
  for (const auto& [doc, keys] : {std::pair{std::string("docs/scene-format.md"), scene},
                                  std::pair{std::string("docs/beam-format.md"), beam}}) {
    const std::set<std::string> listed =
        documented_keys(read_bytes(fs::path(GRANBEAM_SOURCE_DIR) / doc));
    const std::set<std::string> values = doc_names(keys, true), asked = doc_names(keys, false);
    EXPECT_GT(listed.size(), 40u) << doc;
    for (const std::string& key : values) EXPECT_TRUE(listed.count(key)) << doc << " lacks " << key;
    for (const std::string& key : listed)
      EXPECT_TRUE(asked.count(key)) << doc << " lists " << key << ", which no reader asks for";
  }
  fs::remove_all(d);
}
