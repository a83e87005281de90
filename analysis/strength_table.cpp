#include "analysis/strength_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/core/error.hpp"

namespace granbeam::analysis {

std::vector<DatTable> read_friction_fit_tables(const std::vector<std::string>& paths) {
  std::vector<DatTable> fits;
  for (const std::string& p : paths) {
    try {
      fits.push_back(read_dat_table(p));
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
    if (fits.back().note_text("Y0").empty())
      throw InputError(p + ": not a friction-fit table (no Y0 line)");
  }
  return fits;
}

std::string parameter_cell(const DatTable& d, const std::string& key, double scale) {
  const double v = d.note(key), e = d.note(key + "_stderr");
  if (key == "a" && !std::isfinite(v) && !d.note_text("a_lower_bound").empty() &&
      std::isfinite(d.note("a_lower_bound")))
    return fmt::format("> {:.3g}", d.note("a_lower_bound"));
  if (!std::isfinite(v)) return std::string("n/a");
  if (!std::isfinite(e)) return fmt::format("{:.2f}", v / scale);
  const char* spec = std::abs(v / scale) < 1e4 && std::abs(e / scale) < 1e4
                         ? "{:.2f} \u00b1 {:.2f}"
                         : "{:.3g} \u00b1 {:.3g}";
  return fmt::format(fmt::runtime(spec), v / scale, e / scale);
}

TextTable strength_fit_table(std::vector<DatTable> fits) {
  struct Row {
    double e_p;
    std::string label;
    DatTable d;
  };
  std::vector<Row> rows;
  for (DatTable& d : fits) rows.push_back({d.note("E_p"), d.note_text("label"), std::move(d)});
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    return a.e_p != b.e_p ? a.e_p < b.e_p : a.label < b.label;
  });
  TextTable t;
  t.caption =
      "Fit parameters of Y_b(mu_p) = (Y0 - Yinf) exp(-a mu_p) + Yinf for each particle "
      "stiffness E_p and protocol (value \u00b1 standard error).";
  t.columns_markdown = {"E_p (MPa)", "protocol", "Y0 (kPa)", "Yinf (kPa)", "a", "runs"};
  t.columns_latex = {"$E_\\text{p}$ (MPa)",         "protocol", "$Y_\\text{b}^0$ (kPa)",
                     "$Y_\\text{b}^\\infty$ (kPa)", "$a$",      "runs"};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const DatTable& d = rows[k].d;
    const bool first = k == 0 || rows[k - 1].e_p != rows[k].e_p;
    if (first && k > 0) t.group_starts.push_back(k);
    t.rows.push_back({first ? format_or_na(rows[k].e_p / 1e6, "{:g}") : "",
                      rows[k].label.empty() ? "?" : rows[k].label, parameter_cell(d, "Y0", 1e3),
                      parameter_cell(d, "Yinf", 1e3), parameter_cell(d, "a", 1.0),
                      d.note_text("runs_with_Y_b") + "/" + std::to_string(d.rows.size())});
    if (d.note_text("fit_status") != "ok")
      t.footnotes.push_back(fmt::format("E_p = {} MPa, protocol {}: {}",
                                        format_or_na(rows[k].e_p / 1e6, "{:g}"), rows[k].label,
                                        d.note_text("fit_status")));
    for (const std::string& in : d.inputs()) t.provenance.push_back(in);
  }
  t.footnotes.push_back(
      "runs: runs with a Y_b / runs of the sweep group; fit by variable "
      "projection then Levenberg-Marquardt, standard errors from s^2 (J^T J)^-1.");
  return t;
}

}  // namespace granbeam::analysis
