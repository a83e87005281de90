#include "analysis/friction_fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace granbeam::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

namespace {

// Column index (0-based) by name from the "columns: 1:E_p[Pa] 2:mu_init[1] ..." header line.
std::map<std::string, std::size_t> column_indices(const DatTable& d) {
  std::map<std::string, std::size_t> index;
  for (const std::string& h : d.header) {
    if (h.rfind("columns:", 0) != 0) continue;
    static const std::regex column(R"((\d+):([A-Za-z_0-9]+)\[)");
    for (auto it = std::sregex_iterator(h.begin(), h.end(), column); it != std::sregex_iterator();
         ++it)
      index[(*it)[2]] = std::stoul((*it)[1]) - 1;
  }
  return index;
}

// "path config_sha256=<sha> git_describe=<describe>[ status=<status> ...]" as Table::write
// writes an input line.
InputProvenance parse_input_line(const std::string& file, const std::string& line) {
  std::istringstream s(line);
  InputProvenance p;
  std::string token;
  s >> p.path;
  while (s >> token) {
    if (token.rfind("config_sha256=", 0) == 0) p.config_sha256 = token.substr(14);
    if (token.rfind("git_describe=", 0) == 0) p.git_describe = token.substr(13);
    if (token.rfind("status=", 0) == 0) p.status = token.substr(7);
  }
  if (p.path.empty() || p.config_sha256.empty())
    throw std::runtime_error(file + ": input line '" + line + "' names no file and config hash");
  return p;
}

}  // namespace

RunsFromRows friction_runs_from_rows(const std::vector<DatTable>& tables) {
  RunsFromRows r;
  for (const DatTable& d : tables) {
    const auto index = column_indices(d);
    std::size_t col[4];
    const char* names[4] = {"E_p", "mu_p", "E_b", "Y_b"};
    for (int k = 0; k < 4; ++k) {
      const auto it = index.find(names[k]);
      if (it == index.end())
        throw std::runtime_error(d.path + ": no column " + names[k] +
                                 " (not a beam-properties table)");
      col[k] = it->second;
    }
    for (const std::vector<double>& row : d.rows) {
      if (row.size() <= *std::max_element(col, col + 4))
        throw std::runtime_error(d.path + ": a row shorter than its columns line");
      const double y_b = row[col[3]];
      r.runs.push_back({row[col[1]], row[col[2]], y_b, std::isfinite(y_b)});
      r.e_p.push_back(row[col[0]]);
    }
    for (const std::string& in : d.inputs()) r.inputs.push_back(parse_input_line(d.path, in));
  }
  return r;
}

FrictionFit fit_friction_runs(const std::vector<FrictionRun>& runs) {
  std::vector<double> mu, yb;
  for (const FrictionRun& r : runs)
    if (r.has_y_b) mu.push_back(r.mu), yb.push_back(r.y_b);
  FrictionFit f;
  f.runs_with_y_b = mu.size();
  f.status = "ok";
  try {
    f.fit = fit_exponential(mu, yb);
  } catch (const std::invalid_argument& e) {
    f.status =
        fmt::format("not fitted: {} of {} runs have a Y_b ({})", mu.size(), runs.size(), e.what());
    ExponentialFit& x = f.fit;
    x.y0 = x.y_inf = x.rate = x.y0_stderr = x.y_inf_stderr = x.rate_stderr = x.rss = kNaN;
  }
  // A step: the curve drawn is the fitted step, but the table reports a's lower bound, and Y0
  // only where the first point is at mu_p = 0.
  f.reported = f.fit;
  if (f.status == "ok" && !f.fit.rate_resolved) {
    f.status = fmt::format(
        "decay not resolved: Y_b steps between mu_p = {:g} and {:g}, so a > {:.3g} (ln 100 / "
        "step) and Y0 {}",
        f.fit.mu_first, f.fit.mu_second, f.fit.rate_lower_bound,
        f.fit.mu_first == 0.0 ? "is the value at mu_p = 0" : "(at mu_p = 0) is not measured");
    f.reported.rate = f.reported.rate_stderr = f.reported.y0_stderr = kNaN;
    if (f.fit.mu_first != 0.0) f.reported.y0 = kNaN;
  }
  return f;
}

double common_value(const std::vector<double>& values) {
  if (values.empty()) return kNaN;
  for (double v : values)
    if (!(v == values.front())) return kNaN;
  return values.front();
}

Table friction_fit_table(const std::vector<FrictionRun>& runs, const FrictionFit& f,
                         const FrictionFitNotes& notes, std::vector<InputProvenance> inputs) {
  Table t{"friction-fit",
          {},
          std::move(inputs),
          {{"mu_p", "1"}, {"E_b", "Pa"}, {"Y_b", "Pa"}, {"Y_b_fit", "Pa"}},
          {}};
  const ExponentialFit& r = f.reported;
  if (!notes.label.empty()) t.note("label", notes.label);
  t.note("E_p", notes.e_p, "Pa");
  t.note("mu_key", notes.mu_key);
  t.note("filter_strain", notes.filter_strain, "1");
  t.note("model", "Y_b = (Y0 - Yinf) exp(-a mu_p) + Yinf");
  t.note("fit_status", f.status);
  t.note("runs_with_Y_b", std::to_string(f.runs_with_y_b));
  t.note("Y0", r.y0, "Pa");
  t.note("Y0_stderr", r.y0_stderr, "Pa");
  t.note("Yinf", r.y_inf, "Pa");
  t.note("Yinf_stderr", r.y_inf_stderr, "Pa");
  t.note("a", r.rate, "1");
  t.note("a_stderr", r.rate_stderr, "1");
  t.note("a_lower_bound", f.fit.rate_resolved ? kNaN : f.fit.rate_lower_bound, "1");
  t.note("rss", f.fit.rss, "Pa^2");
  for (const FrictionRun& run : runs)
    t.add_row({run.mu, run.e_b, run.has_y_b ? run.y_b : kNaN,
               exponential_model(f.fit.y0, f.fit.y_inf, f.fit.rate, run.mu)});
  std::sort(t.rows.begin(), t.rows.end());
  return t;
}

Table friction_fit_curve(const Table& fit_table, const std::vector<FrictionRun>& runs,
                         const FrictionFit& f) {
  Table c{"friction-fit curve",
          fit_table.notes,
          fit_table.inputs,
          {{"mu_p", "1"}, {"Y_b_fit", "Pa"}},
          {}};
  const auto [lo, hi] =
      std::minmax_element(runs.begin(), runs.end(),
                          [](const FrictionRun& a, const FrictionRun& b) { return a.mu < b.mu; });
  for (int k = 0; k <= 200; ++k) {
    const double m = lo->mu + (hi->mu - lo->mu) * k / 200.0;
    c.add_row({m, exponential_model(f.fit.y0, f.fit.y_inf, f.fit.rate, m)});
  }
  return c;
}

}  // namespace granbeam::analysis
