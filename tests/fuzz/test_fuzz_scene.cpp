// Fuzz family "scene" and "beam": every key the readers know, given an out-of-range value, is
// refused naming it (the keys are those of the readers' own tables: a scene output's
// /parameters/config_effective, every key of the fuzz beam), plus the inputs that ran with
// nonsense before (vanishing radii, a spin of 1e300 rad/s, a fractional vertex index, LAMMPS
// files with absurd diameters or repeated ids, a membrane of millions of vertices).
#include <sstream>

#include <toml++/toml.h>

#include "tests/fuzz/fixtures.hpp"

using namespace granbeam;
using namespace granbeam::fuzz;

namespace {

// Values no reader may accept, whatever the key's type and range.
const std::vector<std::string> kBadValues = {"nan", "inf", "-inf", "1e300", "-1e300"};

std::string effective_config(const fs::path& file) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  return h5::read_string_dataset(f, "/parameters/config_effective");
}

std::string leaf(const std::string& key) {
  return key.substr(key.rfind('.') + 1);
}

// Dotted keys of every leaf of a TOML table (arrays count as leaves).
void leaves(const toml::table& t, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = v.as_table())
      leaves(*sub, key, out);
    else
      out.push_back(key);
  }
}

}  // namespace

TEST(FuzzScene, EveryKeyOfTheSceneReaders_WithAnOutOfRangeValue_IsRefusedNamingTheKey) {
  std::istringstream lines(effective_config(fixtures() / "run.h5"));
  std::vector<std::string> keys;
  for (std::string line; std::getline(lines, line);)
    if (const std::size_t eq = line.find(" = "); eq != std::string::npos)
      keys.push_back(line.substr(0, eq));
  ASSERT_GT(keys.size(), 40u);
  const fs::path d = case_dir("scene_keys");
  write_bytes(d / "prev.h5", "previous output\n");
  std::mt19937 rng(kSeed);
  for (const std::string& key : keys) {
    const std::string value = kBadValues[rng() % kBadValues.size()];
    expect_clean_failure(d, scene_run("--out prev.h5 --set " + key + "=" + value), 2, {leaf(key)},
                         key + " = " + value);
  }
  fs::remove_all(d);
}

TEST(FuzzScene, EveryKeyOfTheBeamReaders_WithAnOutOfRangeValue_IsRefusedNamingTheKey) {
  const toml::table beam = toml::parse_file(kTinyBeam);
  std::vector<std::string> keys;
  leaves(beam, "", keys);
  ASSERT_GT(keys.size(), 20u);
  const fs::path d = case_dir("beam_keys");
  write_bytes(d / "prev.h5", "previous output\n");
  std::mt19937 rng(kSeed + 1);
  for (const std::string& key : keys) {
    const std::string value = kBadValues[rng() % kBadValues.size()];
    toml::table t = beam;
    const std::size_t dot = key.find('.');
    t[key.substr(0, dot)].as_table()->insert_or_assign(key.substr(dot + 1),
                                                       toml::value<std::string>("FUZZVALUE"));
    std::ostringstream os;
    os << t;
    std::string text = os.str();
    // The placeholder string (with its quotes) becomes the bare value: nan, inf, 1e300, ...
    const std::size_t at = text.find("FUZZVALUE");
    ASSERT_NE(at, std::string::npos) << text;
    text.replace(at - 1, 11, value);
    write_bytes(d / "b.toml", text);
    expect_clean_failure(d, stage("prepare", "--config b.toml --out prev.h5"), 2,
                         {"b.toml", leaf(key)}, key + " = " + value);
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
