// The beam-properties tables from their rows (analysis/beam_properties.hpp), and the provenance
// line and number cells the text tables share (analysis/granbeam_file.hpp, analysis/table.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analysis/beam_properties.hpp"

using namespace granbeam::analysis;

namespace {
const double kNaN = std::nan("");
// A bending case of the paper's reference (E_p = 100 MPa, mu_p = 0.3) and a jammed-only case.
std::vector<BeamPropertiesRow> rows() {
  BeamPropertiesRow bent{"A_E100_mu0.3",
                         1e8,
                         0.3,
                         0.3,
                         0.5,
                         30e3,
                         3.456e7,
                         1.2e5,
                         85940,
                         0.6123,
                         5.43216,
                         5.9,
                         {"runs/q/A_E100_mu0.3/bending.h5", "abc", "v1", "complete"}};
  BeamPropertiesRow jammed{"dp_mui0_dp30",
                           5e6,
                           0.0,
                           kNaN,
                           0.55,
                           30e3,
                           kNaN,
                           kNaN,
                           kNaN,
                           0.64,
                           6.1,
                           6.2,
                           {"j.h5", "def", "v1", "interrupted"}};
  return {bent, jammed};
}
}  // namespace

TEST(AnalysisBeamProperties, CaseName_IsTheRunFilesFolder_OrItsStem) {
  EXPECT_EQ(case_name("runs/quick/A_E100_mu0.3/bending.h5"), "A_E100_mu0.3");
  EXPECT_EQ(case_name("jammed.h5"), "jammed");
}

TEST(AnalysisBeamProperties, FormatOrNa_WritesNaAndInfinityAsNa) {
  EXPECT_EQ(format_or_na(85.94, "{:.3g}"), "85.9");
  EXPECT_EQ(format_or_na(kNaN, "{:g}"), "n/a");
  EXPECT_EQ(format_or_na(INFINITY, "{:g}"), "n/a");
}

TEST(AnalysisBeamProperties, ProvenanceLine_NamesAPartialInputsStatusOnly) {
  EXPECT_EQ(provenance_line({"a.h5", "abc", "v1", "complete"}),
            "a.h5 config_sha256=abc git_describe=v1");
  EXPECT_EQ(provenance_line({"a.h5", "abc", "v1", ""}), "a.h5 config_sha256=abc git_describe=v1");
  EXPECT_EQ(provenance_line({"a.h5", "abc", "v1", "interrupted"}),
            "a.h5 config_sha256=abc git_describe=v1 status=interrupted (partial: the frames so "
            "far)");
}

TEST(AnalysisBeamProperties, DatTable_HasOneRowPerCaseInOrder_WithEveryNumberAsGiven) {
  const Table t = beam_properties_table(rows(), {2e-3, 0.002});
  ASSERT_EQ(t.rows.size(), 2u);
  ASSERT_EQ(t.columns.size(), 11u);
  EXPECT_EQ(t.rows[0], (std::vector<double>{1e8, 0.3, 0.3, 0.5, 30e3, 3.456e7, 1.2e5, 85940, 0.6123,
                                            5.43216, 5.9}));
  EXPECT_TRUE(std::isnan(t.rows[1][2]));  // mu_p of a case without bending
  ASSERT_EQ(t.inputs.size(), 2u);
  EXPECT_EQ(t.inputs[1].status, "interrupted");
}

TEST(AnalysisBeamProperties, TextTable_ScalesToMPaAndKPa_AndWritesNaWhereAValueIsMissing) {
  const TextTable x = beam_properties_text(rows());
  ASSERT_EQ(x.rows.size(), 2u);
  EXPECT_EQ(x.rows[0], (std::vector<std::string>{"A_E100_mu0.3", "100", "0.3", "0.3", "0.5", "30",
                                                 "34.6", "85.9", "0.6123", "5.432"}));
  EXPECT_EQ(x.rows[1][1], "5");
  EXPECT_EQ(x.rows[1][3], "n/a");
  EXPECT_EQ(x.rows[1][6], "n/a");
  EXPECT_EQ(x.rows[1][8], "0.6400");
  EXPECT_NE(x.provenance[1].find("status=interrupted"), std::string::npos);
}
