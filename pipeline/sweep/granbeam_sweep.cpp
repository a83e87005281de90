// granbeam-sweep: expands a profile (experiments/<profile>/sweep.toml: one base beam config plus
// sweep definitions) into the studied cases, the resolved config of every stage of every case,
// and a make fragment (runs/<profile>/cases.mk) with one rule per stage output
// (docs/pipeline.md).
//
// Hash stamps: the resolved config of a stage holds only the tables and keys that stage (and the
// stages before it) reads, and it is written to runs/<profile>/configs/<stage>-<sha12>.toml, named
// after the SHA-256 of its text. A stage output depends on that file. Editing a config changes the
// name, so exactly the stages whose resolved config changed rerun; touching a file without
// changing its content changes no name and reruns nothing. Cases whose stage configs are
// identical share one computation: the first case in sweep order owns the file, the others get a
// relative symbolic link to it.
#include <toml++/toml.h>
#include <CLI/CLI.hpp>

#include <unistd.h>
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sim/core/config.hpp"
#include "sim/io/sha256.hpp"

namespace fs = std::filesystem;

namespace {

struct SweepError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const std::vector<std::string> kStages = {"prepare", "jam", "bend"};
const std::map<std::string, std::string> kOutputs = {
    {"prepare", "packing.h5"}, {"jam", "jammed.h5"}, {"bend", "bending.h5"}};
// Tables of the beam config (docs/beam-format.md). A key set by a sweep must live in one of them.
const std::set<std::string> kTables = {"beam",    "grains", "membrane", "tools",
                                       "prepare", "jam",    "bend",     "run"};

int stage_index(const std::string& s) {
  for (std::size_t i = 0; i < kStages.size(); ++i)
    if (kStages[i] == s) return static_cast<int>(i);
  return -1;
}

struct Axis {
  std::string key, label;
  double scale = 1.0;
  std::vector<toml::node_view<const toml::node>> values;
  const toml::array* array = nullptr;
};

struct Case {
  std::string name, sweep;
  int last_stage = 2;
  toml::table config;
  std::string group;           // label+value of the first axis ("" without axes)
  std::string stage_hash[3];   // 12 hex digits of the resolved config's SHA-256
  std::string stage_text[3];   // the resolved config
  std::string stage_owner[3];  // the case that computes this stage's output
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw SweepError(p.string() + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes `text` to `p` through a temporary file and rename; leaves `p` alone (mtime included)
// when it already holds exactly that text, unless `always`.
void write_file(const fs::path& p, const std::string& text, bool always) {
  std::error_code ec;
  if (!always && fs::exists(p, ec)) {
    try {
      if (read_file(p) == text) return;
    } catch (const SweepError&) {
    }
  }
  fs::create_directories(p.parent_path());
  const fs::path tmp = p.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw SweepError(tmp.string() + ": cannot write");
  }
  fs::rename(tmp, p);
}

std::vector<std::string> split_key(const std::string& key, const std::string& where) {
  const std::vector<std::string> parts = granbeam::split_dotted(key);
  if (parts.size() != 2 || parts[0].empty() || parts[1].empty() || !kTables.count(parts[0]))
    throw SweepError(where + ": key '" + key +
                     "' must be <table>.<key> with table one of beam, grains, membrane, tools, "
                     "prepare, jam, bend, run");
  return parts;
}

void set_key(toml::table& config, const std::string& key, const toml::node& value,
             const std::string& where) {
  const auto parts = split_key(key, where);
  if (!config.contains(parts[0])) config.insert(parts[0], toml::table{});
  toml::table* t = config[parts[0]].as_table();
  if (!t) throw SweepError(where + ": '" + parts[0] + "' in the base config is not a table");
  value.visit([&](auto&& v) { t->insert_or_assign(parts[1], v); });
}

const toml::node* get_key(const toml::table& config, const std::string& key,
                          const std::string& where) {
  const auto parts = split_key(key, where);
  const toml::table* t = config[parts[0]].as_table();
  return t ? t->get(parts[1]) : nullptr;
}

std::string format_value(const toml::node& v, double scale) {
  if (auto d = v.value<double>(); d && (v.is_floating_point() || v.is_integer())) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", *d * scale);
    return buf;
  }
  if (auto b = v.value<bool>()) return *b ? "on" : "off";
  if (auto s = v.value<std::string>()) return *s;
  throw SweepError("axis values must be numbers, booleans or strings");
}

// The part of the beam config that stage `s` (and the stages before it) reads: prepare ignores
// [jam], [bend] and the two friction coefficients of the grains (it is frictionless), jam ignores
// [bend] and mu_p. Tables the pipeline does not know are kept for every stage (conservative).
toml::table stage_config(const toml::table& full, int s) {
  toml::table out;
  for (auto&& [k, v] : full) {
    const std::string key(k.str());
    if (key == "bend" && s < 2) continue;
    if (key == "jam" && s < 1) continue;
    if (key == "grains" && v.is_table()) {
      toml::table g = *v.as_table();
      if (s < 2) g.erase("mu_p");
      if (s < 1) g.erase("mu_init");
      out.insert(k, g);
      continue;
    }
    v.visit([&](auto&& x) { out.insert(k, x); });
  }
  return out;
}

std::string to_text(const toml::table& t) {
  std::ostringstream s;
  s << toml::toml_formatter(
      t, toml::format_flags::indentation | toml::format_flags::allow_real_tabs_in_strings);
  s << "\n";
  return s.str();
}

std::string make_name(const std::string& s) {
  // Case and group names end up in make variable names: keep them to a safe alphabet.
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' ||
          c == '+'))
      throw SweepError("case name '" + s +
                       "' has a character make or the shell would misread (use labels and "
                       "values made of letters, digits, '.', '-', '+')");
  return s;
}

struct Profile {
  fs::path dir;
  std::string name;
  std::vector<Case> cases;
  std::vector<std::string> sweeps;
  std::map<std::string, std::vector<std::string>> sweep_cases;
  std::map<std::string, std::vector<std::string>> sweep_groups;
  std::map<std::string, std::string> roles;
};

// A TOML file, or a SweepError naming the file and line.
toml::table parse_toml_file(const fs::path& file) {
  try {
    return toml::parse(read_file(file), file.string());
  } catch (const toml::parse_error& e) {
    throw SweepError(file.string() + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
}

// Refuses a key of `t` outside `known` (listed in the message as `list`).
void check_keys(const toml::table& t, std::initializer_list<std::string_view> known,
                const std::string& where, const std::string& what, const std::string& list) {
  for (auto&& [k, v] : t) {
    (void)v;
    if (std::find(known.begin(), known.end(), k.str()) == known.end())
      throw SweepError(where + ": unknown " + what + " '" + std::string(k.str()) + "' (" + list +
                       ")");
  }
}

// The [[sweep.axis]] tables of one sweep.
std::vector<Axis> read_axes(const toml::table& st, const std::string& sw) {
  std::vector<Axis> axes;
  if (const toml::array* aa = st["axis"].as_array()) {
    for (auto&& an : *aa) {
      const toml::table* at = an.as_table();
      if (!at) throw SweepError(sw + ": [[sweep.axis]] is not a table");
      Axis a;
      check_keys(*at, {"key", "label", "scale", "values"}, sw, "axis key",
                 "key, label, scale, values");
      a.key = (*at)["key"].value_or(std::string());
      split_key(a.key, sw);
      a.label = (*at)["label"].value_or(std::string());
      if (a.label.empty()) throw SweepError(sw + ": axis '" + a.key + "' needs a label");
      make_name(a.label);
      a.scale = (*at)["scale"].value_or(1.0);
      a.array = (*at)["values"].as_array();
      if (!a.array || a.array->empty())
        throw SweepError(sw + ": axis '" + a.key + "' needs a non-empty 'values' array");
      axes.push_back(a);
    }
  }
  return axes;
}

// One case of a sweep: the base config with the sweep's set, the axes' values at idx, and its
// ties.
Case make_case(const std::string& name, int last_stage, const toml::table& base,
               const toml::table& st, const std::vector<Axis>& axes,
               const std::vector<std::size_t>& idx, const std::string& sw,
               const fs::path& base_file) {
  Case c;
  c.sweep = name;
  c.last_stage = last_stage;
  c.config = base;
  c.name = name;
  if (const toml::table* set = st["set"].as_table())
    for (auto&& [k, v] : *set) set_key(c.config, std::string(k.str()), v, sw + " set");
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const toml::node& v = (*axes[a].array)[idx[a]];
    set_key(c.config, axes[a].key, v, sw);
    const std::string part = axes[a].label + format_value(v, axes[a].scale);
    c.name += "_" + part;
    if (a == 0) c.group = part;
  }
  if (const toml::table* tie = st["tie"].as_table())
    for (auto&& [k, v] : *tie) {
      const auto from = v.value<std::string>();
      if (!from) throw SweepError(sw + " tie: '" + std::string(k.str()) + "' needs a key name");
      const toml::node* src = get_key(c.config, *from, sw + " tie");
      if (!src)
        throw SweepError(sw + " tie: '" + *from + "' is set neither by the sweep nor by " +
                         base_file.string());
      set_key(c.config, std::string(k.str()), *src, sw + " tie");
    }
  make_name(c.name);
  return c;
}

// The cases of one [[sweep]] (the Cartesian product of its axes, first axis outermost), added to
// the profile; `names` holds every case name so far.
void expand_sweep(Profile& p, const toml::table& st, const toml::table& base,
                  const fs::path& base_file, const std::string& sw, std::set<std::string>& names) {
  check_keys(st, {"name", "last_stage", "set", "tie", "axis"}, sw, "key",
             "name, last_stage, set, tie, axis");
  const auto name = st["name"].value<std::string>();
  if (!name || name->empty()) throw SweepError(sw + ": missing key 'name'");
  make_name(*name);
  if (std::find(p.sweeps.begin(), p.sweeps.end(), *name) != p.sweeps.end())
    throw SweepError(sw + ": sweep name '" + *name + "' used twice");
  const std::string last = st["last_stage"].value_or(std::string("bend"));
  const int last_stage = stage_index(last);
  if (last_stage < 0) throw SweepError(sw + ": last_stage = '" + last + "' (prepare, jam or bend)");
  const std::vector<Axis> axes = read_axes(st, sw);
  p.sweeps.push_back(*name);
  std::vector<std::size_t> idx(axes.size(), 0);
  while (true) {
    Case c = make_case(*name, last_stage, base, st, axes, idx, sw, base_file);
    if (!names.insert(c.name).second) throw SweepError(sw + ": case '" + c.name + "' twice");
    p.sweep_cases[*name].push_back(c.name);
    auto& groups = p.sweep_groups[*name];
    if (!c.group.empty() && std::find(groups.begin(), groups.end(), c.group) == groups.end())
      groups.push_back(c.group);
    p.cases.push_back(std::move(c));
    std::size_t a = axes.size();
    while (a > 0) {
      --a;
      if (++idx[a] < axes[a].array->size()) break;
      idx[a] = 0;
      if (a == 0) {
        a = axes.size() + 1;
        break;
      }
    }
    if (axes.empty() || a == axes.size() + 1) break;
  }
}

Profile expand(const fs::path& dir) {
  Profile p;
  p.dir = dir;
  p.name = dir.filename().string();
  const fs::path sweep_file = dir / "sweep.toml";
  const std::string where = sweep_file.string();
  if (!fs::exists(sweep_file)) throw SweepError(where + ": no such file (a profile needs one)");
  const toml::table sweep = parse_toml_file(sweep_file);
  check_keys(sweep, {"base", "sweep", "roles"}, where, "key", "base, sweep, roles");
  const auto base_name = sweep["base"].value<std::string>();
  if (!base_name) throw SweepError(where + ": missing key 'base' (the base beam config file)");
  const fs::path base_file = dir / *base_name;
  const toml::table base = parse_toml_file(base_file);
  const toml::array* sweeps = sweep["sweep"].as_array();
  if (!sweeps || sweeps->empty()) throw SweepError(where + ": no [[sweep]] tables");
  std::set<std::string> names;
  for (std::size_t si = 0; si < sweeps->size(); ++si) {
    const toml::table* st = (*sweeps)[si].as_table();
    const std::string sw = where + ": [[sweep]] #" + std::to_string(si + 1);
    if (!st) throw SweepError(sw + " is not a table");
    expand_sweep(p, *st, base, base_file, sw, names);
  }
  if (const toml::table* roles = sweep["roles"].as_table())
    for (auto&& [k, v] : *roles) {
      const auto c = v.value<std::string>();
      make_name(std::string(k.str()));
      if (!c || !names.count(*c))
        throw SweepError(where + ": role '" + std::string(k.str()) +
                         "' names no case of the profile");
      p.roles[std::string(k.str())] = *c;
    }
  // Resolved configs, hashes and owners.
  std::map<std::string, std::string> owner[3];
  for (Case& c : p.cases)
    for (int s = 0; s <= c.last_stage; ++s) {
      const std::string body = to_text(stage_config(c.config, s));
      c.stage_hash[s] = granbeam::sha256_hex(body).substr(0, 12);
      c.stage_text[s] = body;
      c.stage_owner[s] = owner[s].emplace(c.stage_hash[s], c.name).first->second;
    }
  return p;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

std::string config_path(const std::string& runs, const Case& c, int s) {
  return runs + "/configs/" + kStages[s] + "-" + c.stage_hash[s] + ".toml";
}

// Constant apart from the stage: the file's content must depend on nothing but the resolved
// config (a header naming the profile folder would make a copied profile rerun everything).
std::string config_header(int s) {
  return "# Resolved " + kStages[s] +
         "-stage beam config, generated by granbeam-sweep from a profile (docs/pipeline.md): "
         "edit the profile, not this file.\n";
}

std::string makefile(const Profile& p, const std::string& runs) {
  std::ostringstream m;
  m << "# Generated by granbeam-sweep from " << (p.dir / "sweep.toml").string()
    << ": do not edit (docs/pipeline.md).\n";
  std::vector<std::string> all, bend, files[3], owned[3], links;
  for (const Case& c : p.cases) {
    all.push_back(c.name);
    if (c.last_stage == 2) bend.push_back(c.name);
  }
  m << "CASES := " << join(all) << "\n";
  m << "CASES_BEND := " << join(bend) << "\n";
  m << "SWEEPS := " << join(p.sweeps) << "\n";
  for (const auto& sw : p.sweeps) {
    m << "SWEEP_" << sw << " := " << join(p.sweep_cases.at(sw)) << "\n";
    const auto& groups = p.sweep_groups.at(sw);
    m << "GROUPS_" << sw << " := " << join(groups) << "\n";
    for (const auto& g : groups) {
      std::vector<std::string> members;
      for (const Case& c : p.cases)
        if (c.sweep == sw && c.group == g) members.push_back(c.name);
      m << "SWEEP_" << sw << "_" << g << " := " << join(members) << "\n";
    }
  }
  for (const auto& [role, c] : p.roles) m << "ROLE_" << role << " := " << c << "\n";
  std::ostringstream rules;
  for (const Case& c : p.cases)
    for (int s = 0; s <= c.last_stage; ++s) {
      const std::string out = runs + "/" + c.name + "/" + kOutputs.at(kStages[s]);
      files[s].push_back(out);
      rules << "\n# " << c.name << " " << kStages[s] << "\n";
      if (c.stage_owner[s] != c.name) {
        links.push_back(out);
        const std::string target = "../" + c.stage_owner[s] + "/" + kOutputs.at(kStages[s]);
        rules << out << ": " << runs << "/" << c.stage_owner[s] << "/" << kOutputs.at(kStages[s])
              << "\n\t$(call link_stage," << target << ")\n";
        continue;
      }
      owned[s].push_back(out);
      const std::string cfg = config_path(runs, c, s);
      const std::string in = s == 0 ? "" : runs + "/" + c.name + "/" + kOutputs.at(kStages[s - 1]);
      rules << out << ": " << cfg << (in.empty() ? "" : " " + in) << " | $(STAGE_BIN_" << kStages[s]
            << ")\n\t$(call run_stage," << kStages[s] << "," << cfg << ","
            << (in.empty() ? "-" : in) << "," << c.name << ")\n";
    }
  for (int s = 0; s < 3; ++s) {
    m << "RUN_FILES_" << kStages[s] << " := " << join(files[s]) << "\n";
    m << "OWNED_FILES_" << kStages[s] << " := " << join(owned[s]) << "\n";
  }
  m << "LINKED_FILES := " << join(links) << "\n";
  m << "RUN_FILES := $(RUN_FILES_prepare) $(RUN_FILES_jam) $(RUN_FILES_bend)\n";
  m << rules.str();
  return m.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "granbeam-sweep: expand a profile's sweeps into cases, resolved stage configs and a "
      "make fragment (docs/pipeline.md)"};
  app.option_defaults()->always_capture_default();
  app.footer("Profile and sweep format: docs/pipeline.md; beam format: docs/beam-format.md");
  std::string profile, runs, out;
  bool list = false;
  app.add_option("--profile", profile, "profile folder (experiments/<profile>)")->required();
  app.add_option("--runs", runs, "run folder of the profile (runs/<profile>)")->required();
  app.add_option("--makefile", out, "make fragment to write (runs/<profile>/cases.mk)");
  app.add_flag("--list", list, "print one line per case and stage: case stage owner config");
  CLI11_PARSE(app, argc, argv);
  try {
    while (runs.size() > 1 && runs.back() == '/') runs.pop_back();
    const Profile p = expand(fs::path(profile).lexically_normal());
    // Stage configs first (write-if-changed: an unchanged config keeps its mtime), then the
    // fragment that refers to them (always rewritten so that it is newer than its sources).
    for (const Case& c : p.cases)
      for (int s = 0; s <= c.last_stage; ++s)
        if (c.stage_owner[s] == c.name)
          write_file(config_path(runs, c, s), config_header(s) + c.stage_text[s], false);
    if (!out.empty()) write_file(out, makefile(p, runs), true);
    if (list)
      for (const Case& c : p.cases)
        for (int s = 0; s <= c.last_stage; ++s)
          std::cout << c.name << " " << kStages[s] << " " << c.stage_owner[s] << " "
                    << config_path(runs, c, s) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "granbeam-sweep: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
