#include "analysis/paper_table.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "analysis/strength_fit.hpp"

namespace granbeam::analysis {

std::vector<PaperStrengthFit> read_paper_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::vector<PaperStrengthFit> rows;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line[start] == '#') continue;
    std::istringstream s(line);
    double e_mpa = 0, y0 = 0, yi = 0, a = 0;
    PaperStrengthFit r;
    std::string rest;
    if (!(s >> e_mpa >> r.protocol >> y0 >> yi >> a) || (s >> rest) || !(e_mpa > 0) ||
        !std::isfinite(y0) || !std::isfinite(yi) || !(a > 0))
      throw std::runtime_error(path + ":" + std::to_string(n) +
                               ": expected \"E_p[MPa] protocol Y0[kPa] Yinf[kPa] a\" with "
                               "E_p > 0 and a > 0");
    r.e_p = e_mpa * 1e6, r.y0 = y0 * 1e3, r.y_inf = yi * 1e3, r.rate = a;
    rows.push_back(r);
  }
  if (rows.empty()) throw std::runtime_error(path + ": no rows");
  return rows;
}

std::optional<PaperStrengthFit> find_paper_fit(const std::vector<PaperStrengthFit>& table,
                                               double e_p, const std::string& protocol) {
  for (const PaperStrengthFit& r : table)
    if (r.protocol == protocol && std::abs(r.e_p - e_p) <= 1e-9 * r.e_p) return r;
  return std::nullopt;
}

Ratio ratio_to_paper(double ours, double paper, double factor) {
  const double r = ours / paper;
  return {r, std::isfinite(r) && r > 0.0 && r <= factor && r >= 1.0 / factor};
}

namespace {

std::vector<const DatTable*> sorted_fits(const std::vector<DatTable>& fits) {
  std::vector<const DatTable*> order;
  for (const DatTable& d : fits) order.push_back(&d);
  std::stable_sort(order.begin(), order.end(), [](const DatTable* a, const DatTable* b) {
    return a->note("E_p") != b->note("E_p") ? a->note("E_p") < b->note("E_p")
                                            : a->note_text("label") < b->note_text("label");
  });
  return order;
}

std::string number(double v, const char* spec) {
  return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : std::string("n/a");
}

std::string ratio_cell(const Ratio& r) {
  if (!std::isfinite(r.value)) return "n/a";
  return fmt::format("{:.2f}{}", r.value, r.within ? "" : " (!)");
}

// How many ratios lie within the factor, outside it, or are not comparable; both tables end with
// the (!) legend and that count.
struct RatioTally {
  int within = 0, outside = 0, absent = 0;
  void add(const Ratio& r) { (!std::isfinite(r.value) ? absent : r.within ? within : outside)++; }
  void footnotes(TextTable& t, double factor, const std::string& what, const std::string& of,
                 const std::string& absent_why) const {
    t.footnotes.push_back(fmt::format("(!): ours / paper outside [1/{0:g}, {0:g}].", factor));
    t.footnotes.push_back(
        fmt::format("{} of {} {} within {:g}x of {}, {} outside, {} not comparable ({}).", within,
                    within + outside + absent, what, factor, of, outside, absent, absent_why));
  }
};

}  // namespace

TextTable fit_comparison_table(const std::vector<DatTable>& fits,
                               const std::vector<PaperStrengthFit>& paper, double factor) {
  TextTable t;
  t.caption =
      "Y_b(mu_p) = (Y0 - Yinf) exp(-a mu_p) + Yinf: our fit parameters (value \u00b1 "
      "standard error) next to the paper's Table I, and ours / paper.";
  t.columns_markdown = {"E_p (MPa)", "protocol", "Y0 (kPa)", "paper", "ratio", "Yinf (kPa)",
                        "paper",     "ratio",    "a",        "paper", "ratio", "runs"};
  t.columns_latex = {"$E_\\text{p}$ (MPa)",
                     "protocol",
                     "$Y_\\text{b}^0$ (kPa)",
                     "paper",
                     "ratio",
                     "$Y_\\text{b}^\\infty$ (kPa)",
                     "paper",
                     "ratio",
                     "$a$",
                     "paper",
                     "ratio",
                     "runs"};
  RatioTally tally;
  for (const DatTable* d : sorted_fits(fits)) {
    const double e_p = d->note("E_p");
    const std::string label = d->note_text("label");
    const auto p = find_paper_fit(paper, e_p, label);
    std::vector<std::string> row = {number(e_p / 1e6, "{:g}"), label.empty() ? "?" : label};
    auto add = [&](const std::string& key, double scale, double paper_value) {
      const double v = d->note(key), e = d->note(key + "_stderr");
      row.push_back(!std::isfinite(v)  ? std::string("n/a")
                    : std::isfinite(e) ? fmt::format("{:.2f} \u00b1 {:.2f}", v / scale, e / scale)
                                       : fmt::format("{:.2f}", v / scale));
      row.push_back(p ? fmt::format("{:.2f}", paper_value / scale) : "n/a");
      const Ratio r = ratio_to_paper(v, p ? paper_value : std::nan(""), factor);
      row.push_back(ratio_cell(r));
      tally.add(r);
    };
    add("Y0", 1e3, p ? p->y0 : 0.0);
    add("Yinf", 1e3, p ? p->y_inf : 0.0);
    add("a", 1.0, p ? p->rate : 0.0);
    row.push_back(d->note_text("runs_with_Y_b") + "/" + std::to_string(d->rows.size()));
    t.rows.push_back(row);
    if (d->note_text("fit_status") != "ok")
      t.footnotes.push_back(fmt::format("E_p = {} MPa, protocol {}: {}", number(e_p / 1e6, "{:g}"),
                                        label, d->note_text("fit_status")));
    for (const std::string& in : d->inputs()) t.provenance.push_back(in);
  }
  tally.footnotes(t, factor, "parameters", "the paper's", "no fit of ours or no paper value");
  return t;
}

TextTable run_comparison_table(const std::vector<DatTable>& fits,
                               const std::vector<PaperStrengthFit>& paper, double factor) {
  TextTable t;
  t.caption =
      "Each run's ultimate strength Y_b next to the paper's Table I fit of its E_p and protocol "
      "evaluated at its mu_p, and ours / paper.";
  t.columns_markdown = {"E_p (MPa)", "protocol",          "mu_p", "E_b (MPa)",
                        "Y_b (kPa)", "paper's fit (kPa)", "ratio"};
  t.columns_latex = {"$E_\\text{p}$ (MPa)",
                     "protocol",
                     "$\\mu_\\text{p}$",
                     "$E_\\text{b}$ (MPa)",
                     "$Y_\\text{b}$ (kPa)",
                     "paper's fit (kPa)",
                     "ratio"};
  RatioTally tally;
  for (const DatTable* d : sorted_fits(fits)) {
    const double e_p = d->note("E_p");
    const std::string label = d->note_text("label");
    const auto p = find_paper_fit(paper, e_p, label);
    if (!t.rows.empty()) t.group_starts.push_back(t.rows.size());
    for (const std::vector<double>& r : d->rows) {
      if (r.size() < 3) throw std::runtime_error(d->path + ": a row without mu_p, E_b and Y_b");
      const double mu = r[0], y = r[2];
      const double fit = p ? exponential_model(p->y0, p->y_inf, p->rate, mu) : std::nan("");
      const Ratio q = ratio_to_paper(y, fit, factor);
      tally.add(q);
      t.rows.push_back({number(e_p / 1e6, "{:g}"), label.empty() ? "?" : label, number(mu, "{:g}"),
                        number(r[1] / 1e6, "{:.3g}"), number(y / 1e3, "{:.1f}"),
                        number(fit / 1e3, "{:.1f}"), ratio_cell(q)});
    }
    for (const std::string& in : d->inputs()) t.provenance.push_back(in);
  }
  tally.footnotes(t, factor, "runs", "the paper's fit", "no Y_b or no paper row");
  return t;
}

}  // namespace granbeam::analysis
