// Sigma windows, frame strides, local height and height profiles (analysis/windows.hpp) and the
// force-per-contact statistics of contact snapshots (analysis/contact_snapshots.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "analysis/contact_snapshots.hpp"
#include "analysis/windows.hpp"
#include "tests/unit/analysis_fixtures.hpp"

using namespace granbeam;
using namespace granbeam::analysis;

TEST(AnalysisWindows, FrameStride_RoundsTheIncrementToWholeFrames) {
  EXPECT_EQ(frame_stride(1e-4, 5e-4), 5u);
  EXPECT_EQ(frame_stride(2.5e-4, 5e-4), 2u);
  EXPECT_EQ(frame_stride(2.5e-4, 6e-4), 2u);  // 2.4 frames
  EXPECT_EQ(frame_stride(1e-3, 1e-4), 1u);    // never below one frame
  EXPECT_THROW(frame_stride(0.0, 1e-4), std::invalid_argument);
}

TEST(AnalysisWindows, PaperSnapshotSeparation_Is2Point5SecondsAt0Point2MmPerSecondAsAStrain) {
  // 0.5 mm of rod travel on the paper's beam: 5e-4 m x 108 x 0.04 m / (23 x 0.16 m^2).
  EXPECT_NEAR(kPaperSnapshotStrain, 5e-4 * 108 * 0.04 / (23 * 0.16), 1e-18);
  EXPECT_NEAR(kPaperSnapshotStrain, 5.8696e-4, 5e-8);
  // Whole frames nearest it: 6 at the paper profile's 1e-4 (6.0e-4, +2.2%), 2 at the smoke and
  // quick profiles' 2.5e-4 (5.0e-4, -15%).
  EXPECT_EQ(frame_stride(1e-4, kPaperSnapshotStrain), 6u);
  EXPECT_EQ(frame_stride(2.5e-4, kPaperSnapshotStrain), 2u);
}

TEST(AnalysisWindows, SigmaWindow_IsTheFloorOfSigmaOverTheWidth) {
  EXPECT_EQ(sigma_window(0.0, 25e3), 0);
  EXPECT_EQ(sigma_window(24999.0, 25e3), 0);
  EXPECT_EQ(sigma_window(25e3, 25e3), 1);
  EXPECT_EQ(sigma_window(190e3, 25e3), 7);  // the paper's 175-200 kPa
  EXPECT_EQ(sigma_window(-1.0, 25e3), -1);
}

TEST(AnalysisWindows, LocalHeight_OfABentLattice_IsTheStraightOne) {
  // A 10 x 3 x 5 lattice bent into a parabola along x: each column (one slab) is shifted as a
  // whole, so h must be the straight lattice's z - 2a and the half thickness 2.5a everywhere.
  const double a = 1e-3;
  std::vector<Vec3> x;
  std::vector<double> h0;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 5; ++k) {
        const double shift = 0.02 * std::pow((i - 4.5) * a, 2) / a;
        x.push_back({(i + 0.5 + 0.1 * j) * a, j * a, k * a - shift});  // in slab i
        h0.push_back((k - 2) * a);
      }
  const std::vector<double> r(x.size(), 0.5 * a);
  const LocalHeight lh = local_height(x, r, a);
  for (std::size_t n = 0; n < x.size(); ++n) {
    EXPECT_NEAR(lh.h[n], h0[n], 1e-15) << n;
    EXPECT_NEAR(lh.half_thickness[n], 2.5 * a, 1e-15) << n;
  }
}

TEST(AnalysisWindows, HeightProfile_BinsByNormalisedHeight) {
  HeightProfile p(4);
  p.add(-1.0, -2.0, 1.0);  // lowest edge: bin 0
  p.add(-0.6, -1.0, 3.0);  // bin 0
  p.add(0.1, 0.5, 5.0);    // bin 2
  p.add(1.0, 2.0, 7.0);    // the top edge belongs to the last bin
  EXPECT_EQ(p.count(0), 2.0);
  EXPECT_DOUBLE_EQ(p.mean_value(0), 2.0);
  EXPECT_DOUBLE_EQ(p.mean_h(0), -1.5);
  EXPECT_TRUE(std::isnan(p.mean_value(1)));
  EXPECT_EQ(p.count(3), 1.0);
  EXPECT_DOUBLE_EQ(p.xi_centre(0), -0.75);
  EXPECT_DOUBLE_EQ(p.xi_centre(3), 0.75);
}

TEST(AnalysisContacts, ForceSummary_ThresholdIsInclusiveAndNaNRatiosAreNotAtTheLimit) {
  ContactSnapshots c;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  c.normal_force = {6.0, 8.0, 0.0, 1.0};
  c.tangential_force = {8.0, -6.0, 0.0, 0.5};  // a negative magnitude is taken as |F_t|
  c.coulomb_ratio = {0.95, 0.9499, nan, 1.0};
  const ContactForceSummary s = contact_force_summary(c, 0, 4, 0.95);
  EXPECT_EQ(s.contacts, 4u);
  EXPECT_DOUBLE_EQ(s.mean_force, (10.0 + 10.0 + 0.0 + std::hypot(1.0, 0.5)) / 4);
  EXPECT_DOUBLE_EQ(s.mean_normal, 15.0 / 4);
  EXPECT_DOUBLE_EQ(s.mean_tangential, 14.5 / 4);
  EXPECT_EQ(s.at_limit, 2u);
  EXPECT_EQ(s.undefined_ratio, 1u);
  EXPECT_DOUBLE_EQ(s.coulomb_fraction, 0.5);
  const ContactForceSummary sub = contact_force_summary(c, 1, 3, 0.95);
  EXPECT_EQ(sub.at_limit, 0u);
  EXPECT_TRUE(std::isnan(contact_force_summary(c, 2, 2).mean_force));
}
