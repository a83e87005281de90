#pragma once
// The report's table of Y_b(mu_p) fit parameters (granbeam-analyze strength-table;
// docs/analysis.md) from friction-fit tables, and the reading of those tables that it and
// paper-comparison share.
#include <string>
#include <vector>

#include "analysis/table.hpp"

namespace granbeam::analysis {

// The friction-fit tables (.dat) at `paths`, in order. Throws InputError naming the file when one
// cannot be read or is not a friction-fit table (no Y0 note).
std::vector<DatTable> read_friction_fit_tables(const std::vector<std::string>& paths);

// One row per fit sorted by E_p then label (stable: input order within), E_p printed on a group's
// first row and LaTeX rules between groups; each parameter as value ± standard error in kPa (a
// plain number without a finite error, "> bound" for an unresolved a, "n/a" without a value); a
// footnote per fit whose status is not ok.
TextTable strength_fit_table(std::vector<DatTable> fits);

// One parameter cell of strength_fit_table: the note `key` and `key`_stderr divided by scale, to
// two decimals as the paper's table (3 digits for a degenerate fit's huge values).
std::string parameter_cell(const DatTable& fit, const std::string& key, double scale);

}  // namespace granbeam::analysis
