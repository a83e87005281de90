#pragma once
// Checked access to a TOML config: every key read is recorded, so unknown keys (typos) are
// reported with their full dotted name and the file; values are range-checked with units.
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "sim/core/error.hpp"
#include "sim/core/vec3.hpp"

namespace granbeam {

// "a.b.c" -> {"a", "b", "c"} (empty parts kept: callers check them).
std::vector<std::string> split_dotted(const std::string& key);

// Optimal-string-alignment (Damerau-Levenshtein) distance: insertions, deletions,
// substitutions and swaps of two adjacent characters each cost 1.
std::size_t edit_distance(const std::string& a, const std::string& b);

// The candidate closest to `word` by edit_distance, if close enough to be a likely typo:
// distance <= max(1, |word| / 3) (one typo in a short word, one in three letters in a long one) and
// below the length of both (ties: the first candidate).
std::optional<std::string> closest_word(const std::string& word,
                                        const std::vector<std::string>& candidates);

// What Config::check throws: every unknown key and every problem the readers met, complete
// (rethrow_with_typos passes it on unchanged).
struct ConfigProblemsError : InputError {
  using InputError::InputError;
};

// What ConfigTable::fail throws: a problem that stops the reading, with the position of the key
// (line 0: a key without one, e.g. set by --set) so that it can be listed in file order.
struct ConfigKeyError : InputError {
  ConfigKeyError(const std::string& what, std::size_t line, std::size_t column)
      : InputError(what), line(line), column(column) {}
  std::size_t line, column;
};

// One problem of a config and where it is in the file (line 0 for keys without a position:
// they come first; problems at one place keep the order they were met in).
struct ConfigProblem {
  std::size_t line = 0, column = 0;
  std::string text;
};

// What the readers of one Config share: the keys read (used), the values used with defaults
// (effective), the keys asked for (asked, present or not) and the problems met so far.
struct ConfigLedger {
  std::set<std::string> used;
  std::map<std::string, std::string> effective;
  std::set<std::string> asked;
  std::vector<ConfigProblem> problems;
  std::set<std::string> problem_keys;  // the dotted paths that have a problem
};

// At most this many problems are listed, then "... and N more".
inline constexpr std::size_t kMaxListedProblems = 20;

// What a reader asked of one key: the accessor ("number", "integer", "boolean", "string",
// "vec3", "numbers", "strings", "number_or_auto", "table", "table_array", "skip", or "query" for
// has()/is_array() alone), whether the key was present, and the accessor's plausible range
// (NaN where it has none).
struct ConfigKeyUse {
  std::string kind;
  bool present = false;
  double lo = std::numeric_limits<double>::quiet_NaN();
  double hi = std::numeric_limits<double>::quiet_NaN();
};

// Opt-in record of every key the readers ask for, present or absent, by dotted path (array
// elements by index: walls.cylinder.0.radius). While one exists it is the process's recorder
// (the newest, if nested); with none, lookups record nothing and cost one pointer test. Not
// thread-safe: readers run on one thread. The fuzz suite draws its keys from it.
class ConfigKeyRecorder {
 public:
  ConfigKeyRecorder();
  ~ConfigKeyRecorder();
  ConfigKeyRecorder(const ConfigKeyRecorder&) = delete;
  ConfigKeyRecorder& operator=(const ConfigKeyRecorder&) = delete;
  const std::map<std::string, ConfigKeyUse>& keys() const { return keys_; }
  // The first kind other than "query" wins; present is true once any lookup found the key.
  void record(const std::string& path, const char* kind, bool present, double lo, double hi);

 private:
  std::map<std::string, ConfigKeyUse> keys_;
  ConfigKeyRecorder* previous_;
};

// The plausible range and unit of a value: one per quantity that several readers share
// (sim/core/key_rules.hpp), so that they refuse a value alike.
struct KeyRule {
  double lo, hi;
  const char* unit;
};

// One table of a Config. Accessors of values with a fallback (number, boolean, string, vec3,
// number_or_auto) do not stop at a bad value: they note the problem (Config::check lists them
// all, in file order) and return the fallback, so a reader goes on and finds the next one.
// Accessors without a fallback (required keys), integers (counts and seeds, which decide what
// is built) and tables stop the reading with fail(): there is nothing safe to go on with.
class ConfigTable {
 public:
  ConfigTable(const toml::table* t, std::string path, std::string source, ConfigLedger* ledger)
      : t_(t), path_(std::move(path)), source_(std::move(source)), ledger_(ledger) {}

  bool has(const std::string& key) const;
  bool is_array(const std::string& key) const;
  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }
  std::string key_path(const std::string& key) const;

  // Numbers accept TOML integers and floats; [lo, hi] is the plausible range in SI units.
  double number(const std::string& key, double fallback, double lo, double hi,
                const char* unit) const;
  double number(const std::string& key, double lo, double hi, const char* unit) const;  // required
  double number(const std::string& key, double fallback, const KeyRule& rule) const;
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo,
                       std::int64_t hi) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  std::string string(const std::string& key) const;  // required
  Vec3 vec3(const std::string& key, const Vec3& fallback) const;
  Vec3 vec3(const std::string& key) const;                                       // required
  std::vector<double> numbers(const std::string& key, std::size_t count) const;  // required
  std::vector<std::string> strings(const std::string& key) const;                // required
  // "auto" or a number: returns nullopt for "auto".
  std::optional<double> number_or_auto(const std::string& key, double lo, double hi,
                                       const char* unit) const;

  // Marks a key and everything below it as read (keys whose values come from elsewhere,
  // e.g. particles restored from a checkpoint).
  void skip(const std::string& key) const;
  std::optional<ConfigTable> table(const std::string& key) const;
  std::vector<ConfigTable> table_array(const std::string& key) const;
  // Names of the sub-tables (e.g. the materials).
  std::vector<std::string> keys() const;
  // Notes a problem with `key` ("<source>: key '<path>': <what>") at the key's place in the file
  // (the table's place if the key is absent) and returns: the reader goes on.
  // A key has at most one problem: later ones are its consequences and are dropped.
  void problem(const std::string& key, const std::string& what) const;
  // A check computed from other keys too (`given`: their dotted paths from the root): not noted
  // if one of them already has a problem, since it would be a consequence of that one.
  void problem(const std::string& key, const std::string& what,
               std::initializer_list<std::string> given) const;
  // Stops the reading with that problem (ConfigKeyError).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  const toml::node* get(const std::string& key) const;
  void note(const std::string& key, const std::string& value) const;
  // Where the key is in the file: its own position, or its table's if it is absent.
  std::pair<std::size_t, std::size_t> position(const std::string& key) const;
  // Notes that `key` was asked for (the names unknown keys are compared with) and tells the
  // active ConfigKeyRecorder, if any.
  void record(const std::string& key, const char* kind,
              double lo = std::numeric_limits<double>::quiet_NaN(),
              double hi = std::numeric_limits<double>::quiet_NaN()) const;
  const toml::table* t_;
  std::string path_, source_;
  ConfigLedger* ledger_;
};

class Config {
 public:
  // Parses a file (errors name the file and line).
  static Config from_file(const std::string& path);
  static Config from_string(const std::string& text, const std::string& source);
  // A table built in code (the stage scenes): its keys have no position in a file.
  static Config from_table(toml::table table, const std::string& source);

  // Applies `KEY=VALUE` (dotted key, TOML value; bare words become strings).
  void set(const std::string& assignment);
  ConfigTable root();
  // Called when the readers are done: throws ConfigProblemsError listing every key that no
  // reader asked for and every problem the readers noted, one line each in file order (at most
  // kMaxListedProblems, then "... and N more"), each unknown key with the closest key its
  // table's reader knows when that is a likely typo: "unknown key 'run.duratoin' (did you mean
  // 'run.duration'?)".
  void check() const;
  // For a reader that stopped at `e` before check: rethrows `e` together with the problems noted
  // so far and a line for each key present but not yet asked for whose closest key asked for so
  // far in its table is absent and a likely typo of it (the reader's complaint is then often a
  // consequence of the typo), all in file order (`e` at its key's place if it is a
  // ConfigKeyError, else last). Keys not yet asked for with no such near miss are not listed: a
  // reader may still have asked for them later. With nothing to add, `e` itself is rethrown.
  // Must be called from a catch block.
  [[noreturn]] void rethrow_with_typos(const InputError& e) const;
  // The resolved TOML text (overrides applied).
  std::string text() const;
  // Every value the readers used, defaults included, as sorted `dotted.key = value` lines.
  std::string effective_text() const;
  const std::string& source() const { return source_; }
  const toml::table& table() const { return table_; }

 private:
  toml::table table_;
  std::string source_;
  ConfigLedger ledger_;
};

}  // namespace granbeam
