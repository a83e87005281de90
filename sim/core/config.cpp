#include "sim/core/config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "sim/core/error.hpp"
#include "sim/core/file_checks.hpp"

namespace granbeam {

namespace {

bool is_index(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

ConfigKeyRecorder* active_recorder = nullptr;

// 1e+13 rather than 10000000000000, but every digit of 1.2345678: %g where it is exact.
std::string short_number(double v) {
  const std::string g = fmt::format("{:g}", v);
  return std::strtod(g.c_str(), nullptr) == v ? g : fmt::format("{}", v);
}

// "2 m" or, for dimensionless values (unit "-" or empty), "2".
std::string with_unit(double v, const char* unit) {
  const std::string u = unit ? unit : "";
  return u.empty() || u == "-" ? short_number(v) : short_number(v) + " " + u;
}

// "[1e-05, 1] m" or "[1e-06, 1] (dimensionless)".
std::string range_text(double lo, double hi, const char* unit) {
  const std::string u = unit ? unit : "";
  const std::string r = "[" + short_number(lo) + ", " + short_number(hi) + "]";
  return u.empty() || u == "-" ? r + " (dimensionless)" : r + " " + u;
}

// "a number in m" or "a dimensionless number".
std::string number_text(const char* unit) {
  const std::string u = unit ? unit : "";
  return u.empty() || u == "-" ? "a dimensionless number" : "a number in " + u;
}

std::string parent_of(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}

std::string last_of(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

// The names asked for directly below `parent` (the keys its reader knows), present or not.
std::vector<std::string> asked_below(const std::set<std::string>& asked, const std::string& parent,
                                     const std::set<std::string>* absent_only_used) {
  std::vector<std::string> out;
  for (const std::string& k : asked)
    if (parent_of(k) == parent && !(absent_only_used && absent_only_used->count(k)))
      out.push_back(last_of(k));
  return out;
}

// One line per problem, "... and N more" beyond kMaxListedProblems.
std::string problem_list(const std::vector<std::string>& lines, const std::string& source,
                         const char* what) {
  std::string out;
  for (std::size_t i = 0; i < lines.size() && i < kMaxListedProblems; ++i)
    out += (i ? "\n" : "") + lines[i];
  if (lines.size() > kMaxListedProblems)
    out += fmt::format("\n{}: ... and {} more {}", source, lines.size() - kMaxListedProblems, what);
  return out;
}

}  // namespace

std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::optional<std::string> closest_word(const std::string& word,
                                        const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_d = 0;
  for (const std::string& c : candidates) {
    if (c == word) continue;
    const std::size_t d = edit_distance(word, c);
    if (d > std::max<std::size_t>(1, word.size() / 3) || d >= std::min(word.size(), c.size()))
      continue;
    if (!best || d < best_d) {
      best = c;
      best_d = d;
    }
  }
  return best;
}

ConfigKeyRecorder::ConfigKeyRecorder() : previous_(active_recorder) {
  active_recorder = this;
}

ConfigKeyRecorder::~ConfigKeyRecorder() {
  active_recorder = previous_;
}

void ConfigKeyRecorder::record(const std::string& path, const char* kind, bool present, double lo,
                               double hi) {
  auto [it, fresh] = keys_.try_emplace(path);
  ConfigKeyUse& u = it->second;
  if (fresh || (u.kind == "query" && std::string(kind) != "query")) {
    u.kind = kind;
    u.lo = lo;
    u.hi = hi;
  }
  u.present = u.present || present;
}

void ConfigTable::record(const std::string& key, const char* kind, double lo, double hi) const {
  ledger_->asked.insert(key_path(key));
  if (active_recorder) active_recorder->record(key_path(key), kind, t_->contains(key), lo, hi);
}

std::vector<std::string> split_dotted(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

std::string ConfigTable::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::pair<std::size_t, std::size_t> ConfigTable::position(const std::string& key) const {
  if (const toml::node* n = t_->get(key)) return {n->source().begin.line, n->source().begin.column};
  // An absent key is missed where its table ends: after the table's keys (and their typos).
  std::pair<std::size_t, std::size_t> end{t_->source().begin.line, t_->source().begin.column};
  for (const auto& [k, v] : *t_)
    end = std::max(end,
                   std::pair<std::size_t, std::size_t>{v.source().end.line, v.source().end.column});
  return end;
}

void ConfigTable::problem(const std::string& key, const std::string& what) const {
  if (!ledger_->problem_keys.insert(key_path(key)).second) return;
  const auto [line, column] = position(key);
  ledger_->problems.push_back(
      {line, column, fmt::format("{}: key '{}': {}", source_, key_path(key), what)});
}

void ConfigTable::problem(const std::string& key, const std::string& what,
                          std::initializer_list<std::string> given) const {
  for (const std::string& g : given)
    if (ledger_->problem_keys.count(g)) return;
  problem(key, what);
}

void ConfigTable::fail(const std::string& key, const std::string& what) const {
  const auto [line, column] = position(key);
  throw ConfigKeyError(fmt::format("{}: key '{}': {}", source_, key_path(key), what), line, column);
}

const toml::node* ConfigTable::get(const std::string& key) const {
  const toml::node* n = t_->get(key);
  if (n) ledger_->used.insert(key_path(key));
  return n;
}

bool ConfigTable::has(const std::string& key) const {
  record(key, "query");
  return t_->contains(key);
}

void ConfigTable::note(const std::string& key, const std::string& value) const {
  ledger_->effective[key_path(key)] = value;
}

bool ConfigTable::is_array(const std::string& key) const {
  record(key, "query");
  const toml::node* n = t_->get(key);
  return n && n->is_array();
}

namespace {

// What is wrong with `n` as a number in [lo, hi] (nullopt: nothing; its value in *v).
std::optional<std::string> number_problem(const toml::node& n, double lo, double hi,
                                          const char* unit, double* v) {
  const auto f = n.value<double>();
  if (!f || !(n.is_floating_point() || n.is_integer()))
    return fmt::format("expected {}", number_text(unit));
  if (!std::isfinite(*f) || *f < lo || *f > hi)
    return fmt::format("value {} is outside the plausible range {}", with_unit(*f, unit),
                       range_text(lo, hi, unit));
  *v = *f;
  return std::nullopt;
}

// What is wrong with `n` as an array of `count` finite numbers (values in *out).
std::optional<std::string> numbers_problem(const toml::node& n, std::size_t count,
                                           std::vector<double>* out) {
  const toml::array* a = n.as_array();
  if (!a || a->size() != count) return fmt::format("expected an array of {} numbers", count);
  for (const toml::node& e : *a) {
    auto v = e.value<double>();
    if (!v || !(e.is_floating_point() || e.is_integer()) || !std::isfinite(*v))
      return fmt::format("expected an array of {} finite numbers", count);
    out->push_back(*v);
  }
  return std::nullopt;
}

}  // namespace

double ConfigTable::number(const std::string& key, double lo, double hi, const char* unit) const {
  record(key, "number", lo, hi);
  const toml::node* n = get(key);
  if (!n) fail(key, fmt::format("missing ({})", number_text(unit)));
  double v = 0.0;
  if (const auto p = number_problem(*n, lo, hi, unit, &v)) fail(key, *p);
  note(key, fmt::format("{:.17g}", v));
  return v;
}

double ConfigTable::number(const std::string& key, double fallback, double lo, double hi,
                           const char* unit) const {
  record(key, "number", lo, hi);
  double v = fallback;
  if (const toml::node* n = get(key))
    if (const auto p = number_problem(*n, lo, hi, unit, &v)) {
      problem(key, *p);
      v = fallback;
    }
  note(key, fmt::format("{:.17g}", v));
  return v;
}

double ConfigTable::number(const std::string& key, double fallback, const KeyRule& rule) const {
  return number(key, fallback, rule.lo, rule.hi, rule.unit);
}

std::int64_t ConfigTable::integer(const std::string& key, std::int64_t fallback, std::int64_t lo,
                                  std::int64_t hi) const {
  record(key, "integer", static_cast<double>(lo), static_cast<double>(hi));
  const toml::node* n = get(key);
  std::int64_t v = fallback;
  if (n) {
    if (!n->is_integer()) fail(key, "expected an integer");
    v = *n->value<std::int64_t>();
    if (v < lo || v > hi)
      fail(key,
           fmt::format("value {} is outside the plausible range [{}, {}] (an integer)", v, lo, hi));
  }
  note(key, std::to_string(v));
  return v;
}

bool ConfigTable::boolean(const std::string& key, bool fallback) const {
  record(key, "boolean");
  const toml::node* n = get(key);
  bool v = fallback;
  if (n) {
    if (n->is_boolean())
      v = *n->value<bool>();
    else
      problem(key, "expected true or false");
  }
  note(key, v ? "true" : "false");
  return v;
}

std::string ConfigTable::string(const std::string& key, const std::string& fallback) const {
  record(key, "string");
  const toml::node* n = get(key);
  std::string v = fallback;
  if (n) {
    if (n->is_string())
      v = *n->value<std::string>();
    else
      problem(key, "expected a string");
  }
  std::ostringstream os;
  os << toml::value<std::string>(v);
  note(key, os.str());
  return v;
}

std::string ConfigTable::string(const std::string& key) const {
  record(key, "string");
  const toml::node* n = get(key);
  if (!n) fail(key, "missing (a string)");
  if (!n->is_string()) fail(key, "expected a string");
  return string(key, "");
}

std::vector<double> ConfigTable::numbers(const std::string& key, std::size_t count) const {
  record(key, "numbers");
  const toml::node* n = get(key);
  if (!n) fail(key, fmt::format("missing (an array of {} numbers)", count));
  std::vector<double> out;
  if (const auto p = numbers_problem(*n, count, &out)) fail(key, *p);
  note(key, fmt::format("[{:.17g}]", fmt::join(out, ", ")));
  return out;
}

std::vector<std::string> ConfigTable::strings(const std::string& key) const {
  record(key, "strings");
  const toml::node* n = get(key);
  const toml::array* a = n ? n->as_array() : nullptr;
  if (!a) fail(key, "expected an array of strings");
  std::vector<std::string> out;
  for (const toml::node& e : *a) {
    if (!e.is_string()) fail(key, "expected an array of strings");
    out.push_back(*e.value<std::string>());
  }
  return out;
}

Vec3 ConfigTable::vec3(const std::string& key) const {
  record(key, "vec3");
  const auto v = numbers(key, 3);
  return {v[0], v[1], v[2]};
}

Vec3 ConfigTable::vec3(const std::string& key, const Vec3& fallback) const {
  record(key, "vec3");
  Vec3 v = fallback;
  if (const toml::node* n = get(key)) {
    std::vector<double> out;
    if (const auto p = numbers_problem(*n, 3, &out))
      problem(key, *p);
    else
      v = {out[0], out[1], out[2]};
  }
  note(key, fmt::format("[{:.17g}, {:.17g}, {:.17g}]", v.x, v.y, v.z));
  return v;
}

std::optional<double> ConfigTable::number_or_auto(const std::string& key, double lo, double hi,
                                                  const char* unit) const {
  record(key, "number_or_auto", lo, hi);
  if (!has(key)) {
    note(key, "\"auto\"");
    return std::nullopt;
  }
  const toml::node* n = get(key);
  double v = 0.0;
  if (n->is_string()) {
    if (string(key, "") != "auto") {
      problem(key, fmt::format("expected \"auto\" or {}", number_text(unit)));
      note(key, "\"auto\"");
    }
    return std::nullopt;
  }
  if (const auto p = number_problem(*n, lo, hi, unit, &v)) {
    problem(key, *p);
    note(key, "\"auto\"");
    return std::nullopt;
  }
  note(key, fmt::format("{:.17g}", v));
  return v;
}

void ConfigTable::skip(const std::string& key) const {
  record(key, "skip");
  const toml::node* n = get(key);
  if (!n) return;
  std::function<void(const toml::node&, const std::string&)> mark = [&](const toml::node& x,
                                                                        const std::string& p) {
    ledger_->used.insert(p);
    if (const toml::table* t = x.as_table()) {
      for (const auto& [k, v] : *t) mark(v, p + "." + std::string(k.str()));
    } else if (const toml::array* a = x.as_array()) {
      for (std::size_t i = 0; i < a->size(); ++i) mark((*a)[i], p + "." + std::to_string(i));
    }
  };
  mark(*n, key_path(key));
}

std::optional<ConfigTable> ConfigTable::table(const std::string& key) const {
  record(key, "table");
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  const toml::table* t = n->as_table();
  if (!t) fail(key, "expected a table");
  return ConfigTable(t, key_path(key), source_, ledger_);
}

std::vector<ConfigTable> ConfigTable::table_array(const std::string& key) const {
  record(key, "table_array");
  std::vector<ConfigTable> out;
  const toml::node* n = get(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  const auto is_table = [](const toml::node& e) { return e.is_table(); };
  if (!a || !std::all_of(a->begin(), a->end(), is_table))
    fail(key, "expected an array of tables ([[" + key_path(key) + "]])");
  for (std::size_t i = 0; i < a->size(); ++i) {
    out.emplace_back((*a)[i].as_table(), key_path(key) + "." + std::to_string(i), source_, ledger_);
    ledger_->used.insert(out.back().path());
  }
  return out;
}

std::vector<std::string> ConfigTable::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : *t_) out.emplace_back(k.str());
  return out;
}

Config Config::from_file(const std::string& path) {
  require_regular_input(path, "config file");  // a FIFO or device would block or never end
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open config file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return from_string(ss.str(), path);
}

Config Config::from_string(const std::string& text, const std::string& source) {
  Config c;
  c.source_ = source;
  try {
    c.table_ = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", source, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  return c;
}

Config Config::from_table(toml::table table, const std::string& source) {
  Config c;
  c.source_ = source;
  c.table_ = std::move(table);
  return c;
}

void Config::set(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set '{}': expected KEY=VALUE", assignment));
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  // One value on one line: a line break would let the rest of the text pass unread.
  if (assignment.find_first_of("\n\r") != std::string::npos)
    throw InputError(fmt::format("--set {}: the value contains a line break", key));
  toml::table holder;
  try {
    holder = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    holder = toml::table{};
    holder.insert_or_assign("v", value);  // a bare word is a string
  }
  if (holder.size() != 1 || !holder.contains("v"))
    throw InputError(fmt::format("--set {}: '{}' is not one TOML value", key, value));
  const auto parts = split_dotted(key);
  for (const std::string& part : parts)
    if (part.empty()) throw InputError(fmt::format("--set {}: empty part in the key", key));
  toml::node* cur = &table_;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (toml::table* t = cur->as_table()) {
      if (!t->contains(parts[i])) t->insert(parts[i], toml::table{});
      cur = t->get(parts[i]);
    } else if (toml::array* a = cur->as_array(); a && is_index(parts[i])) {
      // Digits only (is_index), but possibly more than any index: compare as text length first.
      const std::size_t idx = parts[i].size() > 9 ? a->size() : std::stoul(parts[i]);
      if (idx >= a->size())
        throw InputError(
            fmt::format("--set {}: index {} out of range in {}", key, parts[i], source_));
      cur = a->get(idx);
    } else {
      throw InputError(fmt::format("--set {}: '{}' is not a table in {}", key, parts[i], source_));
    }
  }
  toml::table* t = cur->as_table();
  if (!t) throw InputError(fmt::format("--set {}: parent is not a table in {}", key, source_));
  t->insert_or_assign(parts.back(), *holder.get("v"));
}

ConfigTable Config::root() {
  return ConfigTable(&table_, "", source_, &ledger_);
}

std::string Config::effective_text() const {
  std::string out;
  for (const auto& [k, v] : ledger_.effective) out += k + " = " + v + "\n";
  return out;
}

namespace {

struct Unknown {
  std::size_t line, column, order;
  std::string path;
};

// Keys (tables, arrays of tables and leaves) that no reader asked for, in file order; below an
// unknown table only the table itself. Keys added by --set have no position and come first.
std::vector<Unknown> unknown_keys(const toml::table& root, const std::set<std::string>& used) {
  std::vector<Unknown> out;
  std::function<void(const toml::node&, const std::string&)> walk = [&](const toml::node& n,
                                                                        const std::string& p) {
    const bool known = p.empty() || used.count(p);
    if (!known) {
      out.push_back({n.source().begin.line, n.source().begin.column, out.size(), p});
      return;
    }
    if (const toml::table* t = n.as_table()) {
      for (const auto& [k, v] : *t)
        walk(v, p.empty() ? std::string(k.str()) : p + "." + std::string(k.str()));
    } else if (const toml::array* a = n.as_array(); a && !a->empty() && a->front().is_table()) {
      for (std::size_t i = 0; i < a->size(); ++i) walk((*a)[i], p + "." + std::to_string(i));
    }
  };
  walk(root, "");
  std::sort(out.begin(), out.end(), [](const Unknown& x, const Unknown& y) {
    return std::tie(x.line, x.column, x.order) < std::tie(y.line, y.column, y.order);
  });
  return out;
}

}  // namespace

namespace {

// "<source>: unknown key 'a.b'" with " (did you mean 'a.c'?)" where a likely typo.
std::string unknown_key_line(const std::string& source, const Unknown& u,
                             const std::optional<std::string>& near) {
  const std::string parent = parent_of(u.path);
  return near ? fmt::format("{}: unknown key '{}' (did you mean '{}'?)", source, u.path,
                            parent.empty() ? *near : parent + "." + *near)
              : fmt::format("{}: unknown key '{}'", source, u.path);
}

// The texts of `problems` in file order (ties: in the order met).
std::vector<std::string> in_file_order(std::vector<ConfigProblem> problems) {
  std::stable_sort(problems.begin(), problems.end(),
                   [](const ConfigProblem& x, const ConfigProblem& y) {
                     return std::tie(x.line, x.column) < std::tie(y.line, y.column);
                   });
  std::vector<std::string> lines;
  for (ConfigProblem& p : problems) lines.push_back(std::move(p.text));
  return lines;
}

}  // namespace

void Config::check() const {
  std::vector<ConfigProblem> all;
  for (const Unknown& u : unknown_keys(table_, ledger_.used)) {
    const auto near =
        closest_word(last_of(u.path), asked_below(ledger_.asked, parent_of(u.path), nullptr));
    all.push_back({u.line, u.column, unknown_key_line(source_, u, near)});
  }
  for (const ConfigProblem& p : ledger_.problems) all.push_back(p);
  if (!all.empty())
    throw ConfigProblemsError(problem_list(in_file_order(all), source_, "problems"));
}

void Config::rethrow_with_typos(const InputError& e) const {
  std::vector<ConfigProblem> all;
  for (const Unknown& u : unknown_keys(table_, ledger_.used)) {
    if (ledger_.asked.count(u.path)) continue;  // asked for and refused: the reader's complaint
    // Only near misses of keys the reader asked for and did not find.
    const auto near =
        closest_word(last_of(u.path), asked_below(ledger_.asked, parent_of(u.path), &ledger_.used));
    if (near) all.push_back({u.line, u.column, unknown_key_line(source_, u, near)});
  }
  for (const ConfigProblem& p : ledger_.problems) all.push_back(p);
  if (all.empty()) throw;
  // The check that stopped the reading: at its key's place, or last if it has none.
  const auto* k = dynamic_cast<const ConfigKeyError*>(&e);
  all.push_back(
      {k ? k->line : std::numeric_limits<std::size_t>::max(), k ? k->column : 0, e.what()});
  throw InputError(problem_list(in_file_order(all), source_, "problems"));
}

std::string Config::text() const {
  std::ostringstream os;
  os << table_;
  return os.str();
}

}  // namespace granbeam
