// The report's table of Y_b(mu_p) fit parameters from friction-fit tables
// (analysis/strength_table.hpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "analysis/strength_table.hpp"
#include "sim/core/error.hpp"

using namespace granbeam;
using namespace granbeam::analysis;

namespace {
// A friction-fit table's notes as friction-fit writes them (Table::note: "key = value unit").
DatTable fit(double e_p, const std::string& label, const std::string& status,
             std::vector<std::string> params, std::size_t runs) {
  DatTable d;
  d.header = {"label = " + label, "E_p = " + std::to_string(e_p) + " Pa", "fit_status = " + status,
              "runs_with_Y_b = " + std::to_string(runs)};
  d.header.insert(d.header.end(), params.begin(), params.end());
  d.header.push_back("input = runs/" + label + std::to_string(int(e_p / 1e6)) + "/bending.h5");
  d.rows.assign(4, {0.0, 0.0, 0.0, 0.0});
  return d;
}
const std::vector<std::string> kResolved = {
    "Y0 = 20630 Pa", "Y0_stderr = 1500 Pa", "Yinf = 96150 Pa",      "Yinf_stderr = 2100 Pa",
    "a = 6.67 1",    "a_stderr = 0.5 1",    "a_lower_bound = NaN 1"};
}  // namespace

TEST(AnalysisStrengthTable, ParameterCell_IsValuePlusMinusErrorInKPaToTwoDecimals) {
  const DatTable d = fit(1e8, "A", "ok", kResolved, 4);
  EXPECT_EQ(parameter_cell(d, "Y0", 1e3), "20.63 \u00b1 1.50");
  EXPECT_EQ(parameter_cell(d, "a", 1.0), "6.67 \u00b1 0.50");
}

TEST(AnalysisStrengthTable, ParameterCell_OfAStep_IsTheLowerBoundOfA_AndNaWithoutValue) {
  const DatTable d =
      fit(1e8, "B", "decay not resolved: ...",
          {"Y0 = NaN Pa", "Y0_stderr = NaN Pa", "Yinf = 50000 Pa", "Yinf_stderr = NaN Pa",
           "a = NaN 1", "a_stderr = NaN 1", "a_lower_bound = 15.35056729 1"},
          4);
  EXPECT_EQ(parameter_cell(d, "a", 1.0), "> 15.4");
  EXPECT_EQ(parameter_cell(d, "Y0", 1e3), "n/a");
  EXPECT_EQ(parameter_cell(d, "Yinf", 1e3), "50.00");  // no finite error: the value alone
}

TEST(AnalysisStrengthTable, ParameterCell_OfADegenerateFit_UsesThreeDigits) {
  const DatTable d = fit(1e8, "A", "ok", {"Y0 = 2.5e10 Pa", "Y0_stderr = 3e11 Pa"}, 4);
  EXPECT_EQ(parameter_cell(d, "Y0", 1e3), "2.5e+07 \u00b1 3e+08");
}

TEST(AnalysisStrengthTable, Rows_SortByStiffnessThenProtocol_WithOneRulePerNewStiffness) {
  const TextTable t =
      strength_fit_table({fit(1e8, "B", "ok", kResolved, 3), fit(5e6, "A", "ok", kResolved, 4),
                          fit(1e8, "A", "not fitted: 2 of 4", kResolved, 2)});
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0][0], "5");
  EXPECT_EQ(t.rows[1][0], "100");
  EXPECT_EQ(t.rows[1][1], "A");
  EXPECT_EQ(t.rows[2][0], "");  // the same stiffness: printed once
  EXPECT_EQ(t.rows[2][1], "B");
  EXPECT_EQ(t.rows[1][5], "2/4");
  EXPECT_EQ(t.group_starts, (std::vector<std::size_t>{1}));
  ASSERT_EQ(t.footnotes.size(), 2u);  // the fit that is not ok, then the method
  EXPECT_EQ(t.footnotes[0], "E_p = 100 MPa, protocol A: not fitted: 2 of 4");
  EXPECT_EQ(t.provenance.size(), 3u);
}

TEST(AnalysisStrengthTable, ReadFrictionFitTables_NamesAFileThatIsNotAFit) {
  const std::string path = ::testing::TempDir() + "/strength_table_not_a_fit.dat";
  std::ofstream(path) << "# granbeam-analyze provenance (v1)\n# total_wall_time = 3 s\n1 2\n";
  try {
    read_friction_fit_tables({path});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": not a friction-fit table (no Y0 line)");
  }
  EXPECT_THROW(read_friction_fit_tables({path + ".missing"}), InputError);
  std::remove(path.c_str());
}
