// D_min over a bending run in sigma windows: one pair's D_min and heights, the windows, and the
// tables built from the pairs (analysis/d2min_windows.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "analysis/d2min_windows.hpp"
#include "tests/unit/analysis_fixtures.hpp"

using namespace granbeam;
using namespace granbeam::analysis;

namespace {
// A pair with given D_min per particle (all valid), heights h and stress.
PairD2min pair(double sigma, long window, std::vector<double> dmin, std::vector<double> h) {
  PairD2min p;
  p.sigma = sigma, p.window = window, p.dmin = std::move(dmin), p.h = std::move(h);
  p.valid.assign(p.dmin.size(), 1);
  for (double v : p.h) p.xi.push_back(v);  // half thickness 1
  return p;
}
}  // namespace

TEST(AnalysisD2minWindows, PairOfAnAffineShear_HasZeroDmin_AndTheLatticeHeights) {
  // A 6^3 lattice of touching grains (a = 2R) sheared by 1%: an affine map, so D2min = 0 for
  // every particle with enough contacts and neighbours; the local height is z - 2.5 a.
  const double a = 1e-3;
  const auto x0 = test_support::cubic_lattice(6, a);
  std::vector<Vec3> x1;
  for (const Vec3& p : x0) x1.push_back({p.x + 0.01 * p.z, p.y, p.z});
  const double radius = 0.5 * a * (1 + 1e-9);  // overlapping neighbours: in contact
  const std::vector<double> r0(x0.size(), radius);
  WindowOptions w;
  w.min_contacts = 3;
  const PairD2min p = pair_d2min(x0, x1, r0, w);
  EXPECT_NEAR(p.d_mean, 2.0 * radius, 1e-13 * a);  // a sum of 216 radii: n eps rounding
  // Every slab holds whole columns: faces at -R and 5a + R, half thickness 2.5a + R.
  const double half = 2.5 * a + radius;
  std::size_t valid = 0;
  for (std::size_t i = 0; i < x0.size(); ++i) {
    EXPECT_NEAR(p.h[i], x0[i].z - 2.5 * a, 1e-15) << i;
    EXPECT_NEAR(p.xi[i], (x0[i].z - 2.5 * a) / half, 1e-12) << i;
    if (!p.valid[i]) continue;
    ++valid;
    EXPECT_NEAR(p.dmin[i], 0.0, 1e-6) << i;
  }
  EXPECT_GT(valid, 0u);
  EXPECT_EQ(valid + p.excluded, x0.size());
}

TEST(AnalysisD2minWindows, WindowsPresent_AreSortedAndUnique) {
  std::vector<PairD2min> pairs = {pair(0, 3, {}, {}), pair(0, 1, {}, {}), pair(0, 3, {}, {}),
                                  pair(0, -1, {}, {})};
  EXPECT_EQ(windows_present(pairs), (std::vector<long>{-1, 1, 3}));
}

TEST(AnalysisD2minWindows, PairNearestWindowCentre_IsTheFirstNearest) {
  // Window 1 of width 10 is centred on 15.
  const std::vector<PairD2min> pairs = {pair(11, 1, {}, {}), pair(14, 1, {}, {}),
                                        pair(16, 1, {}, {}), pair(15.2, 2, {}, {})};
  EXPECT_EQ(pair_nearest_window_centre(pairs, 1, 10.0).sigma, 14.0);  // 14 and 16 tie: first
  EXPECT_THROW(pair_nearest_window_centre(pairs, 5, 10.0), std::invalid_argument);
}

TEST(AnalysisD2minWindows, MeanTable_AveragesValidParticlesAboveAndBelowTheMidPlane) {
  PairD2min p = pair(20e3, 0, {1.0, 2.0, 3.0, 100.0}, {0.5, -0.5, 0.0, 0.5});
  p.valid[3] = 0;  // excluded: left out of every mean and of the count
  p.ref = 4, p.cur = 6, p.epsilon = 1e-3, p.phi = 0.6;
  Table t{"t", {}, {}, {}, {}};
  fill_mean_table(t, {p});
  ASSERT_EQ(t.rows.size(), 1u);
  const std::vector<double>& row = t.rows[0];
  ASSERT_EQ(row.size(), t.columns.size());
  EXPECT_EQ(row[0], 4.0);
  EXPECT_EQ(row[1], 6.0);
  EXPECT_DOUBLE_EQ(row[5], 2.0);  // (1 + 2 + 3) / 3
  EXPECT_DOUBLE_EQ(row[6], 1.0);  // top (h > 0): particle 0 only
  EXPECT_DOUBLE_EQ(row[7], 2.5);  // bottom (h <= 0): particles 1 and 2
  EXPECT_EQ(row[8], 0.6);
  EXPECT_EQ(row[9], 3.0);
}

TEST(AnalysisD2minWindows, HeightTable_HasOneBlockPerWindowWithTheWindowsMeanStress) {
  const std::vector<PairD2min> pairs = {pair(10e3, 0, {1.0, 3.0}, {-0.9, 0.9}),
                                        pair(20e3, 0, {3.0, 5.0}, {-0.9, 0.9}),
                                        pair(30e3, 1, {7.0, 7.0}, {-0.9, 0.9})};
  WindowOptions w;
  w.window = 25e3, w.height_bins = 2;
  Table t{"t", {}, {}, {}, {}};
  fill_height_table(t, pairs, windows_present(pairs), w);
  ASSERT_EQ(t.rows.size(), 4u);  // 2 windows x 2 bins
  EXPECT_EQ(t.block_starts, (std::vector<std::size_t>{0, 2}));
  // Window 0: [0, 25 kPa), two pairs, mean sigma 15 kPa; bottom bin (1 + 3) / 2, top (3 + 5) / 2.
  EXPECT_EQ(t.rows[0][1], 0.0);
  EXPECT_EQ(t.rows[0][2], 25e3);
  EXPECT_EQ(t.rows[0][3], 15e3);
  EXPECT_EQ(t.rows[0][4], 2.0);
  EXPECT_DOUBLE_EQ(t.rows[0][7], 2.0);
  EXPECT_DOUBLE_EQ(t.rows[1][7], 4.0);
  EXPECT_EQ(t.rows[2][3], 30e3);
}

TEST(AnalysisD2minWindows, LocalPhiRows_TakeDeltaPhiOfInteriorCellsIntoTheMeans) {
  PairD2min p = pair(100e3, 4, {1.0, 2.0, 3.0}, {0.5, 0.5, -0.5});
  p.epsilon = 0.02;
  VoronoiVolumes v0, v1;
  v0.volume_fraction = {0.60, 0.60, 0.60}, v1.volume_fraction = {0.62, 0.70, 0.55};
  v0.on_boundary = {0, 1, 0}, v1.on_boundary = {0, 0, 0};  // particle 1 on the membrane
  Table t{"t", {}, {}, local_phi_columns(), {}};
  const std::string means = add_local_phi_rows(t, p, 4, v0, v1, 0.01);
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0][2], 1.0);  // epsilon 0.02 > epsilon_Y 0.01: above Y_b
  EXPECT_NEAR(t.rows[1][8], 0.10, 1e-15);
  EXPECT_EQ(t.rows[1][9], 1.0);
  // Top: particle 0 only (particle 1 is on the boundary), +0.02; bottom: particle 2, -0.05.
  EXPECT_NE(means.find("top 0.02 (1 cells)"), std::string::npos) << means;
  EXPECT_NE(means.find("bottom -0.05 (1 cells)"), std::string::npos) << means;
  Table u{"u", {}, {}, local_phi_columns(), {}};
  add_local_phi_rows(u, p, 4, v0, v1, std::nan(""));
  EXPECT_TRUE(std::isnan(u.rows[0][2]));  // no Y_b: neither above nor below
}
