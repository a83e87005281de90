// The paper's Table I as the repository holds it, and our fits and runs set beside it.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "analysis/paper_table.hpp"
#include "analysis/strength_fit.hpp"

using namespace granbeam::analysis;

namespace {

const std::string kTable = std::string(GRANBEAM_SOURCE_DIR) + "/experiments/paper_table_I.dat";

DatTable fit_table(double e_p, const std::string& label, double y0, double yinf, double a,
                   std::vector<std::vector<double>> rows) {
  DatTable d;
  d.path = "fit.dat";
  d.header = {"label = " + label,
              "E_p = " + std::to_string(e_p) + " Pa",
              "fit_status = ok",
              "runs_with_Y_b = " + std::to_string(rows.size()),
              "Y0 = " + std::to_string(y0) + " Pa",
              "Y0_stderr = 1000 Pa",
              "Yinf = " + std::to_string(yinf) + " Pa",
              "Yinf_stderr = 1000 Pa",
              "a = " + std::to_string(a) + " 1",
              "a_stderr = 0.1 1"};
  d.rows = std::move(rows);
  return d;
}

}  // namespace

TEST(PaperTable, TheRepositorysTableI_HasEightRows_AndGives86kPaForProtocolAAt100MPaAndMu03) {
  const auto t = read_paper_table(kTable);
  ASSERT_EQ(t.size(), 8u);
  const auto a100 = find_paper_fit(t, 1.0e8, "A");
  ASSERT_TRUE(a100.has_value());
  // (20.63 - 96.15) exp(-6.67 * 0.3) + 96.15 = 85.94 kPa: the "about 86 kPa" of the text.
  EXPECT_NEAR(exponential_model(a100->y0, a100->y_inf, a100->rate, 0.3), 85.94e3, 10.0);
  EXPECT_FALSE(find_paper_fit(t, 2.0e7, "A").has_value());
  EXPECT_FALSE(find_paper_fit(t, 1.0e8, "C").has_value());
}

TEST(PaperTable, AMalformedLine_IsNamedWithItsFileAndLine) {
  const std::string path = ::testing::TempDir() + "/paper_table_bad.dat";
  std::ofstream(path) << "# comment\n100 A 20.63 96.15\n";
  try {
    read_paper_table(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":2:"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(PaperTable, RunComparison_DividesEachRunsYbByThePaperFitAtItsMu_AndCountsThoseWithin1p5x) {
  const auto paper = read_paper_table(kTable);
  const auto b = *find_paper_fit(paper, 1.0e8, "B");
  const double p03 = exponential_model(b.y0, b.y_inf, b.rate, 0.3);
  const double p12 = exponential_model(b.y0, b.y_inf, b.rate, 1.2);
  const auto t = run_comparison_table(
      {fit_table(1.0e8, "B", 0, 0, 1, {{0.3, 8e6, p03, 0}, {1.2, 8e6, 2.0 * p12, 0}})}, paper, 1.5);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].back(), "1.00");
  EXPECT_EQ(t.rows[1].back(), "2.00 (!)");
  bool counted = false;
  for (const std::string& f : t.footnotes) counted |= f.rfind("1 of 2 runs within 1.5x", 0) == 0;
  EXPECT_TRUE(counted);
}

TEST(PaperTable, FitComparison_GivesOursOverThePapersForEachParameter) {
  const auto paper = read_paper_table(kTable);
  // Ours: Y0 at the paper's value, Yinf 1.6x the paper's (outside 1.5x), a half the paper's.
  const auto t = fit_table(5.0e6, "A", 18.31e3, 1.6 * 35.78e3, 0.5 * 251.52, {});
  const auto c = fit_comparison_table({t}, paper, 1.5);
  ASSERT_EQ(c.rows.size(), 1u);
  const auto& r = c.rows[0];
  EXPECT_EQ(r[3], "18.31");
  EXPECT_EQ(r[4], "1.00");
  EXPECT_EQ(r[7], "1.60 (!)");
  EXPECT_EQ(r[10], "0.50 (!)");
}
