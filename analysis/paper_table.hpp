#pragma once
// The paper's Table I (its Y_b(mu_p) fit parameters per particle stiffness and protocol) and the
// comparison of our fits and runs with it (docs/analysis.md, "Comparison with the paper").
#include <optional>
#include <string>
#include <vector>

#include "analysis/table.hpp"

namespace granbeam::analysis {

struct PaperStrengthFit {
  double e_p = 0.0;  // Pa
  std::string protocol;
  double y0 = 0.0, y_inf = 0.0;  // Pa
  double rate = 0.0;             // a
};

// Reads experiments/paper_table_I.dat's format: "E_p[MPa] protocol Y0[kPa] Yinf[kPa] a" per line,
// '#' comments. Throws std::runtime_error naming the file and line for anything else.
std::vector<PaperStrengthFit> read_paper_table(const std::string& path);

// The row for a stiffness (Pa, matched to 1e-9 relative) and protocol, if the paper has one.
std::optional<PaperStrengthFit> find_paper_fit(const std::vector<PaperStrengthFit>& table,
                                               double e_p, const std::string& protocol);

// ours / paper and whether it lies within a factor `factor` either way (false for a non-finite or
// non-positive ratio).
struct Ratio {
  double value;
  bool within;
};
Ratio ratio_to_paper(double ours, double paper, double factor);

// Our Y_b(mu_p) fits (friction-fit tables: notes E_p, label, Y0, Yinf, a with their stderr,
// runs_with_Y_b, fit_status) next to the paper's Table I: one row per fit, sorted by E_p then
// protocol, each parameter as ours, the paper's and ours / paper; a footnote counts the
// parameters within `factor` of the paper's.
TextTable fit_comparison_table(const std::vector<DatTable>& fits,
                               const std::vector<PaperStrengthFit>& paper, double factor);

// Every run's Y_b (the friction-fit tables' rows: mu_p, E_b, Y_b, ...) next to the paper's fit of
// its stiffness and protocol evaluated at its mu_p: a comparison that needs no fit of ours (a
// partial row has too few runs for one).
TextTable run_comparison_table(const std::vector<DatTable>& fits,
                               const std::vector<PaperStrengthFit>& paper, double factor);

}  // namespace granbeam::analysis
