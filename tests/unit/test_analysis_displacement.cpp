// The displacement analysis' beam centre and motion, neutral plane and grid
// (analysis/displacement.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/displacement.hpp"

using namespace granbeam;
using namespace granbeam::analysis;

namespace {
// A straight beam of grains on a lattice of spacing a: x in [0, L], y in [-a, a], z = 0 .. 3a.
std::vector<Vec3> beam(double length, double a) {
  std::vector<Vec3> x;
  for (int i = 0; i * a <= length + 1e-12; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = 0; k < 4; ++k) x.push_back({i * a, j * a, k * a});
  return x;
}
std::vector<Vec3> shifted(std::vector<Vec3> x, const Vec3& s) {
  for (Vec3& p : x) p += s;
  return x;
}
}  // namespace

TEST(AnalysisDisplacement, BeamCentre_IsTheMidspanMidHeight_AndARigidShiftIsItsMotion) {
  const double a = 0.01, length = 0.40;
  const auto x0 = beam(length, a);
  const Vec3 s{1e-4, -2e-4, -3e-3};  // a beam sunk by 3 mm
  const BeamCentre c = locate_beam_centre(x0, shifted(x0, s), length, a);
  EXPECT_NEAR(c.point.x, 0.20, 1e-15);
  EXPECT_EQ(c.point.y, 0.0);
  EXPECT_NEAR(c.point.z, 1.5 * a, 1e-15);  // midway between the layers z = 0 and 3a
  EXPECT_EQ(c.length, length);
  EXPECT_EQ(c.source, "");
  // Every grain moved by s: the normalised kernel average is s up to rounding.
  EXPECT_NEAR(c.motion.x, s.x, 1e-15);
  EXPECT_NEAR(c.motion.y, s.y, 1e-15);
  EXPECT_NEAR(c.motion.z, s.z, 1e-15);
}

TEST(AnalysisDisplacement, BeamCentre_WithoutBeamLength_TakesTheDefaultLength) {
  const auto x0 = beam(kDefaultBeamLength, 0.01);
  const BeamCentre c = locate_beam_centre(x0, x0, std::nan(""), 0.01);
  EXPECT_NEAR(c.point.x, 0.5 * kDefaultBeamLength, 1e-15);
  EXPECT_NE(c.source.find("beam.length unset"), std::string::npos) << c.source;
}

TEST(AnalysisDisplacement, BeamCentre_OfAShortBodyWithoutBeamConfig_IsItsBoundingBoxCentre) {
  // 0.1 m long, nowhere near x = 0.2 m: the centre of the reference frame's bounding box.
  const double a = 0.01;
  const auto x0 = shifted(beam(0.1, a), {0.5, 0.0, 0.0});
  const BeamCentre c = locate_beam_centre(x0, x0, std::nan(""), a);
  EXPECT_NEAR(c.point.x, 0.55, 1e-15);
  EXPECT_NEAR(c.point.z, 1.5 * a, 1e-15);
  EXPECT_NEAR(c.length, 0.1, 1e-15);
  EXPECT_NE(c.source.find("bounding box"), std::string::npos) << c.source;
  EXPECT_EQ(c.motion.x, 0.0);
}

TEST(AnalysisDisplacement, BeamCentre_WithASetLengthAndNoGrainAtMidspan_NamesTheMidspan) {
  const auto x0 = beam(0.1, 0.01);
  try {
    locate_beam_centre(x0, x0, 1.0, 0.01);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "no grain within d_mean of x = L/2 = 0.5 m");
  }
}

TEST(AnalysisDisplacement, NeutralPlane_InterpolatesBinMeans_AndIgnoresGrainsAtCentreAndEnds) {
  // Four layers z = 0, 1, 2, 3 (a = 1, R = 1/2): the local faces at -1/2 and 7/2, half thickness
  // 2, h = -3/2 .. 3/2, xi = -3/4, -1/4, 1/4, 3/4 in bins 1, 3, 6, 8 of 10 (centres -0.7, -0.3,
  // 0.3, 0.7); dr_x = -(h - 1/4), negative above h = 1/4.
  const double a = 1.0, length = 40.0;
  std::vector<Vec3> x, u;
  for (int i = 0; i <= 40; ++i)
    for (int k = 0; k < 4; ++k) {
      x.push_back({i * a, 0.0, k * a});
      const double h = k * a - 1.5 * a;
      // Grains within d_mean of the centre and within 2 d_mean of the ends carry a large value
      // that would move the crossing if they were used.
      const double ax = std::abs(i * a - 0.5 * length);
      const bool used = ax >= a && ax <= 0.5 * length - 2 * a;
      u.push_back({used ? -(h - 0.25) : 100.0, 0.0, 0.0});
    }
  const std::vector<double> r(x.size(), 0.5 * a);
  BeamCentre c;
  c.point = {0.5 * length, 0.0, 1.5 * a}, c.length = length;
  const BeamNeutralPlane np = beam_neutral_plane(x, r, u, c, a);
  // Bin means: +1.75 (xi -0.7), +0.75 (-0.3), -0.25 (0.3), -1.25 (0.7). Scanning down, the sign
  // changes between 0.3 and -0.3: xi = 0.3 + (-0.25 / (-0.25 - 0.75)) (-0.6) = 0.15.
  EXPECT_EQ(np.plane.crossings, 1);
  EXPECT_NEAR(np.plane.xi, 0.15, 1e-15);
  EXPECT_NEAR(np.h, 0.15 * 2.0 * a, 1e-15);  // xi times the half thickness 2a
}

TEST(AnalysisDisplacement, GridNodes_SpanTheBoxInWholeSpacings_XFastest) {
  const auto q = grid_nodes({0, 0, 0}, {0.3, 0.1, 0.2}, 0.1);
  // x: 0 .. 0.3 (4 nodes; the 1e-12 slack keeps 0.30000000000000004), y: 2, z: 3.
  ASSERT_EQ(q.size(), 4u * 2u * 3u);
  EXPECT_NEAR(q[1].x, 0.1, 1e-15);
  EXPECT_EQ(q[1].y, 0.0);
  EXPECT_NEAR(q[4].y, 0.1, 1e-15);
  EXPECT_NEAR(q.back().z, 0.2, 1e-15);
  EXPECT_THROW(grid_nodes({0, 0, 0}, {1, 1, 1}, 0.0), std::invalid_argument);
}
