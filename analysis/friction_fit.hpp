#pragma once
// Y_b(mu_p) over the runs of a sweep group (granbeam-analyze friction-fit; docs/analysis.md): the
// exponential fit of the runs that have a Y_b, what the table reports of it (a step that the
// sampling does not resolve bounds a from below only), and the table and its sampled curve.
#include <cstddef>
#include <string>
#include <vector>

#include "analysis/strength_fit.hpp"
#include "analysis/table.hpp"

namespace granbeam::analysis {

// One bending run: its friction coefficient, E_b and Y_b (NaN where it has none).
struct FrictionRun {
  double mu = 0.0, e_b = 0.0, y_b = 0.0;
  bool has_y_b = false;
};

struct FrictionFit {
  ExponentialFit fit;       // as fitted (NaN parameters when not fitted); draws the curve
  ExponentialFit reported;  // what the table reports: a step's a and Y0 NaN where not measured
  std::string status;       // "ok", "not fitted: ..." or "decay not resolved: ..."
  std::size_t runs_with_y_b = 0;
};

// fit_exponential over the runs with a Y_b. Too few of them: status "not fitted" and NaN
// parameters (the table is still written). A step (the decay completes between the two smallest
// mu_p): a and the standard errors are not reported, nor Y0 unless the first point is at
// mu_p = 0, where it is measured.
FrictionFit fit_friction_runs(const std::vector<FrictionRun>& runs);

// The runs of beam-properties tables (.dat: the pipeline's beam_properties_<protocol>.dat or an
// archived case's row, docs/pipeline.md "Archived cases"): each row's mu_p, E_b and Y_b (has_y_b
// where it is finite) and E_p, found by their names in the "columns:" line, and each table's
// inputs as the runs' provenance. Throws std::runtime_error naming the file when a column is
// missing or an input line does not parse.
struct RunsFromRows {
  std::vector<FrictionRun> runs;
  std::vector<double> e_p;
  std::vector<InputProvenance> inputs;
};
RunsFromRows friction_runs_from_rows(const std::vector<DatTable>& tables);

// The same value in every run, else NaN (mixed particle stiffness E_p in one fit).
double common_value(const std::vector<double>& values);

// What the fit table notes besides the fit: the label (omitted when empty), E_p, the config key of
// mu_p and the Y_b filter.
struct FrictionFitNotes {
  std::string label, mu_key;
  double e_p = 0.0, filter_strain = 0.0;
};

// One row per run sorted by mu_p (mu_p, E_b, Y_b, the fitted Y_b at mu_p), the fit in the notes;
// `inputs` the runs' provenance.
Table friction_fit_table(const std::vector<FrictionRun>& runs, const FrictionFit& f,
                         const FrictionFitNotes& notes, std::vector<InputProvenance> inputs);

// The fitted curve at 201 points from the smallest to the largest mu_p of the runs, with the fit
// table's notes and inputs.
Table friction_fit_curve(const Table& fit_table, const std::vector<FrictionRun>& runs,
                         const FrictionFit& f);

}  // namespace granbeam::analysis
