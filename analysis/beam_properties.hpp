#pragma once
// The beam properties of every case (granbeam-analyze beam-properties; docs/analysis.md): E_b, Y_b
// and phi_bend of a bending run, phi and z of a jammed packing, as a .dat table and as the
// Markdown and LaTeX table of the report.
#include <string>
#include <vector>

#include "analysis/bending_curve.hpp"
#include "analysis/granbeam_file.hpp"
#include "analysis/table.hpp"

namespace granbeam::analysis {

// One case; NaN where the case has no such value (no bending stage, no Y_b, a key its beam
// config does not set).
struct BeamPropertiesRow {
  std::string case_name;
  double e_p, mu_init, mu_p, phi_init, dp;  // Pa, 1, 1, 1, Pa
  double e_b, e_b_stderr, y_b;              // Pa
  double phi, z, z_without_rattlers;        // 1
  InputProvenance provenance;
};

// The case of a run file: its folder's name (runs/<profile>/<case>/bending.h5), or the file's stem
// where it has no folder.
std::string case_name(const std::string& path);

// A bending file (epsilon and sigma recorded): E_b and Y_b of its first loading branch, phi and z
// of its first frame (the onset of bending), mu_p its friction; any other file (a jammed packing):
// phi and z of its last frame, mu_init its friction where grains.mu_init is unset.
BeamPropertiesRow beam_properties_row(const GranbeamFile& f, const CurveOptions& o);

// The .dat table, one row per case in the given order.
Table beam_properties_table(const std::vector<BeamPropertiesRow>& rows, const CurveOptions& o);

// The report's table: E_p and dp in MPa and kPa, E_b and Y_b to 3 digits, phi_bend to 4 decimals,
// z to 3.
TextTable beam_properties_text(const std::vector<BeamPropertiesRow>& rows);

}  // namespace granbeam::analysis
