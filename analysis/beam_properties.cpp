#include "analysis/beam_properties.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "analysis/frame_coordination.hpp"

namespace granbeam::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

std::string case_name(const std::string& path) {
  const std::filesystem::path p(path);
  return p.has_parent_path() ? p.parent_path().filename().string() : p.stem().string();
}

BeamPropertiesRow beam_properties_row(const GranbeamFile& f, const CurveOptions& o) {
  const bool bending = f.has_observable("epsilon") && f.has_observable("sigma");
  BeamPropertiesRow row{};
  row.case_name = case_name(f.path());
  row.e_p = optional_config_number(f, "materials.grain.youngs_modulus");
  row.mu_init = optional_config_number(f, "grains.mu_init");
  // A jammed packing's grains carry the friction they were jammed with.
  if (std::isnan(row.mu_init) && !bending)
    row.mu_init = optional_config_number(f, "materials.grain.friction");
  row.mu_p = bending ? optional_config_number(f, "materials.grain.friction") : kNaN;
  row.phi_init = optional_config_number(f, "grains.phi_init");
  row.dp = optional_config_number(f, "jam.dp_target");
  row.e_b = row.e_b_stderr = row.y_b = kNaN;
  if (bending) {
    const BendingCurve c = read_bending_curve(f, o);
    row.e_b = c.stiffness.modulus, row.e_b_stderr = c.stiffness.modulus_stderr, row.y_b = c.yb();
  }
  row.phi = kNaN;
  if (f.has_observable("volume_fraction")) {
    const Series s = f.observable("volume_fraction");
    if (!s.value.empty()) row.phi = bending ? s.value.front() : s.value.back();
  }
  const Coordination c = frame_coordination(f, bending ? 0 : -1);
  row.z = c.z, row.z_without_rattlers = c.z_without_rattlers;
  row.provenance = input_provenance(f);
  return row;
}

Table beam_properties_table(const std::vector<BeamPropertiesRow>& rows, const CurveOptions& o) {
  Table t{"beam-properties", {}, {}, {}, {}};
  t.note("rows",
         "one per input, in input order; bending files give E_b, Y_b (first loading "
         "branch), phi_bend and z of their first frame; jammed files phi and z of their "
         "last frame; z_without_rattlers counts that frame's membrane contacts (and a last "
         "frame's plane contacts) as walls");
  t.note("filter_strain", o.filter_strain, "1");
  t.columns = {{"E_p", "Pa"},
               {"mu_init", "1"},
               {"mu_p", "1 (NaN: no bending)"},
               {"phi_init", "1"},
               {"dp", "Pa"},
               {"E_b", "Pa"},
               {"E_b_stderr", "Pa"},
               {"Y_b", "Pa"},
               {"phi_bend", "1"},
               {"z", "1"},
               {"z_without_rattlers", "1"}};
  for (const BeamPropertiesRow& r : rows) {
    t.add_row({r.e_p, r.mu_init, r.mu_p, r.phi_init, r.dp, r.e_b, r.e_b_stderr, r.y_b, r.phi, r.z,
               r.z_without_rattlers});
    t.inputs.push_back(r.provenance);
  }
  return t;
}

TextTable beam_properties_text(const std::vector<BeamPropertiesRow>& rows) {
  TextTable text;
  text.caption =
      "Beam properties of every case: stiffness E_b, ultimate strength Y_b, volume "
      "fraction at the onset of bending phi_bend and coordination number z.";
  text.columns_markdown = {"case",     "E_p (MPa)", "mu_init",   "mu_p",     "phi_init",
                           "dp (kPa)", "E_b (MPa)", "Y_b (kPa)", "phi_bend", "z"};
  text.columns_latex = {"case",
                        "$E_\\text{p}$ (MPa)",
                        "$\\mu_\\text{init}$",
                        "$\\mu_\\text{p}$",
                        "$\\phi_\\text{init}$",
                        "$\\Delta p$ (kPa)",
                        "$E_\\text{b}$ (MPa)",
                        "$Y_\\text{b}$ (kPa)",
                        "$\\phi_\\text{bend}$",
                        "$z$"};
  for (const BeamPropertiesRow& r : rows) {
    text.rows.push_back({r.case_name, format_or_na(r.e_p / 1e6, "{:g}"),
                         format_or_na(r.mu_init, "{:g}"), format_or_na(r.mu_p, "{:g}"),
                         format_or_na(r.phi_init, "{:g}"), format_or_na(r.dp / 1e3, "{:g}"),
                         format_or_na(r.e_b / 1e6, "{:.3g}"), format_or_na(r.y_b / 1e3, "{:.3g}"),
                         format_or_na(r.phi, "{:.4f}"), format_or_na(r.z, "{:.3f}")});
    text.provenance.push_back(provenance_line(r.provenance));
  }
  text.footnotes = {
      "n/a: not bent (prepare and jam only), no Y_b found (no sign change of "
      "sigma'' after the initial rise), or the key is not set in the case's beam "
      "config. z: particle contacts per particle, rattlers included."};
  return text;
}

}  // namespace granbeam::analysis
