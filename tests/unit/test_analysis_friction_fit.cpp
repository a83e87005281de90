// Y_b(mu_p) over the runs of a sweep group: the fit, what its table reports and its curve
// (analysis/friction_fit.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/friction_fit.hpp"

using namespace granbeam::analysis;

namespace {
constexpr double kY0 = 40e3, kYinf = 120e3, kRate = 4.0;  // Pa, Pa, 1
double model(double mu) {
  return exponential_model(kY0, kYinf, kRate, mu);
}
// Runs at the given mu_p on the exact model, listed in the order given (unsorted on purpose).
std::vector<FrictionRun> exact_runs(const std::vector<double>& mu) {
  std::vector<FrictionRun> runs;
  for (double m : mu) runs.push_back({m, 8e6, model(m), true});
  return runs;
}
double note(const Table& t, const std::string& key) {
  for (const std::string& n : t.notes)
    if (n.rfind(key + " = ", 0) == 0) return std::stod(n.substr(key.size() + 3));
  return std::nan("");
}
std::string note_text(const Table& t, const std::string& key) {
  for (const std::string& n : t.notes)
    if (n.rfind(key + " = ", 0) == 0) return n.substr(key.size() + 3);
  return "";
}
}  // namespace

TEST(AnalysisFrictionFit, ExactRuns_RecoverTheModel_AndTheTableIsSortedByMu) {
  const auto runs = exact_runs({0.9, 0.1, 0.5, 0.3, 0.7, 0.0});
  const FrictionFit f = fit_friction_runs(runs);
  EXPECT_EQ(f.status, "ok");
  EXPECT_EQ(f.runs_with_y_b, 6u);
  EXPECT_NEAR(f.reported.y0, kY0, 1e-6 * kY0);
  EXPECT_NEAR(f.reported.y_inf, kYinf, 1e-6 * kYinf);
  EXPECT_NEAR(f.reported.rate, kRate, 1e-6 * kRate);
  const Table t = friction_fit_table(runs, f, {"A", "materials.grain.friction", 1e8, 2e-3}, {});
  ASSERT_EQ(t.rows.size(), 6u);
  for (std::size_t k = 0; k + 1 < t.rows.size(); ++k) EXPECT_LT(t.rows[k][0], t.rows[k + 1][0]);
  for (const auto& row : t.rows) EXPECT_NEAR(row[3], model(row[0]), 1e-6 * model(row[0]));
  EXPECT_EQ(note_text(t, "label"), "A");
  EXPECT_EQ(note(t, "E_p"), 1e8);
  EXPECT_TRUE(std::isnan(note(t, "a_lower_bound")));  // resolved: no bound
}

TEST(AnalysisFrictionFit, TooFewRunsWithYb_AreNotFitted_ButStillTabled) {
  auto runs = exact_runs({0.0, 0.3, 0.6, 0.9});
  runs[2].has_y_b = false, runs[2].y_b = std::nan("");
  const FrictionFit f = fit_friction_runs(runs);
  EXPECT_EQ(f.status.rfind("not fitted: 3 of 4 runs have a Y_b (", 0), 0u) << f.status;
  EXPECT_TRUE(std::isnan(f.reported.y0));
  const Table t = friction_fit_table(runs, f, {"", "k", 1e8, 2e-3}, {});
  EXPECT_EQ(t.rows.size(), 4u);
  EXPECT_TRUE(std::isnan(t.rows[2][2]));  // the run without a Y_b: NaN, not dropped
  EXPECT_EQ(note_text(t, "label"), "");   // no label: no label line
}

TEST(AnalysisFrictionFit, AStep_ReportsOnlyTheLowerBoundOfA_AndY0OnlyAtMuZero) {
  // Y_b jumps between the first two mu_p (tests/unit/test_analysis_strength_fit.cpp).
  const std::vector<double> y = {10e3, 50e3, 50.4e3, 49.8e3};
  for (double first : {0.3, 0.0}) {
    std::vector<FrictionRun> runs;
    const std::vector<double> mu = {first, 0.6, 0.9, 1.2};
    for (std::size_t k = 0; k < mu.size(); ++k) runs.push_back({mu[k], 8e6, y[k], true});
    const FrictionFit f = fit_friction_runs(runs);
    EXPECT_EQ(f.status.rfind("decay not resolved: Y_b steps between mu_p = ", 0), 0u) << f.status;
    EXPECT_TRUE(std::isnan(f.reported.rate));
    EXPECT_TRUE(std::isnan(f.reported.rate_stderr));
    EXPECT_FALSE(std::isnan(f.fit.rate));  // the curve still draws the fitted step
    EXPECT_EQ(std::isnan(f.reported.y0), first != 0.0);
    const Table t = friction_fit_table(runs, f, {"B", "k", 1e8, 2e-3}, {});
    EXPECT_NEAR(note(t, "a_lower_bound"), std::log(100.0) / (0.6 - first), 1e-3);
  }
}

TEST(AnalysisFrictionFit, CommonValue_IsNaNForMixedOrMissingValues) {
  EXPECT_EQ(common_value({5e6, 5e6}), 5e6);
  EXPECT_TRUE(std::isnan(common_value({5e6, 1e7})));
  EXPECT_TRUE(std::isnan(common_value({5e6, std::nan("")})));
  EXPECT_TRUE(std::isnan(common_value({})));
}

TEST(AnalysisFrictionFit, Curve_Samples201PointsFromTheSmallestToTheLargestMu) {
  const auto runs = exact_runs({0.9, 0.1, 0.5, 0.3, 0.7});
  const FrictionFit f = fit_friction_runs(runs);
  const Table t = friction_fit_table(runs, f, {"A", "k", 1e8, 2e-3}, {});
  const Table c = friction_fit_curve(t, runs, f);
  ASSERT_EQ(c.rows.size(), 201u);
  EXPECT_EQ(c.rows.front()[0], 0.1);
  EXPECT_NEAR(c.rows.back()[0], 0.9, 1e-15);
  EXPECT_NEAR(c.rows[100][1], model(0.5), 1e-6 * model(0.5));
  EXPECT_EQ(c.notes, t.notes);
}

TEST(AnalysisFrictionFit, RunsFromRows_TakeTheColumnsByName_AndTheInputLinesAsProvenance) {
  // Two beam-properties tables (an archived case's row each), columns in the table's order; the
  // second case has no Y_b.
  auto row_table = [](const std::string& path, const std::string& sha, std::vector<double> row) {
    DatTable d;
    d.path = path;
    d.header = {"granbeam-analyze beam-properties (test)",
                "input = runs/p/" + path + " config_sha256=" + sha + " git_describe=abc123",
                "columns: 1:E_p[Pa] 2:mu_init[1] 3:mu_p[1 (NaN: no bending)] 4:phi_init[1] "
                "5:dp[Pa] 6:E_b[Pa] 7:E_b_stderr[Pa] 8:Y_b[Pa] 9:phi_bend[1] 10:z[1] "
                "11:z_without_rattlers[1]"};
    d.rows = {std::move(row)};
    return d;
  };
  const double nan = std::nan("");
  const RunsFromRows r = friction_runs_from_rows(
      {row_table("a.dat", "s1", {1e8, 0.3, 0.6, 0.5, 9e4, 7.2e6, 1e5, 1.18e5, 0.62, 5.5, 5.4}),
       row_table("b.dat", "s2", {1e8, 0.3, 1.2, 0.5, 9e4, 7.1e6, 1e5, nan, 0.62, 5.4, 5.3})});
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(r.runs[0].mu, 0.6);
  EXPECT_EQ(r.runs[0].e_b, 7.2e6);
  EXPECT_EQ(r.runs[0].y_b, 1.18e5);
  EXPECT_TRUE(r.runs[0].has_y_b);
  EXPECT_FALSE(r.runs[1].has_y_b);
  EXPECT_EQ(common_value(r.e_p), 1e8);
  ASSERT_EQ(r.inputs.size(), 2u);
  EXPECT_EQ(r.inputs[1].path, "runs/p/b.dat");
  EXPECT_EQ(r.inputs[1].config_sha256, "s2");
  EXPECT_EQ(r.inputs[1].git_describe, "abc123");
}

TEST(AnalysisFrictionFit, RunsFromRows_WithoutAYbColumn_NameTheFile) {
  DatTable d;
  d.path = "not_beam_properties.dat";
  d.header = {"columns: 1:E_p[Pa] 2:mu_p[1] 3:E_b[Pa]"};
  d.rows = {{1e8, 0.3, 7e6}};
  try {
    (void)friction_runs_from_rows({d});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not_beam_properties.dat: no column Y_b"),
              std::string::npos)
        << e.what();
  }
}
