// Issue 4, item 4: the confining pressure A_T dp n_T, inward, one third per vertex.
#include <gtest/gtest.h>

#include "tests/membrane/membrane_fixtures.hpp"

using namespace granbeam;
using namespace granbeam::membrane_test;

namespace {

Vec3 total_pressure_force(State& s, double dp) {
  MembranePressure pressure(PressureRamp{dp, dp, 0.0, 0.0});
  Workspace ws;
  std::fill(s.membrane.force.begin(), s.membrane.force.end(), Vec3{});
  pressure.add_forces(s, ws);
  Vec3 f;
  for (const Vec3& v : s.membrane.force) f += v;
  return f;
}

}  // namespace

TEST(MembranePressure, ClosedMembrane_TotalPressureForceIsZero_OneFaceCarriesDpTimesArea) {
  const double dp = 9.0e4;
  const Vec3 lo{0.0, -0.04, -0.02}, hi{0.4, 0.04, 0.02};
  State s;
  s.membrane = membrane_from_mesh(cuboid_mesh(lo, hi, 2.35e-3), kEm, kThickness, kRhoM);
  const double area = 2 * (0.4 * 0.08 + 0.4 * 0.04 + 0.08 * 0.04);
  const Vec3 f = total_pressure_force(s, dp);
  EXPECT_LT(norm(f), 1e-12 * dp * area) << f.x << " " << f.y << " " << f.z;
  // Every vertex is pushed inwards (dp > 0 is a vacuum inside).
  const Vec3 c = (lo + hi) * 0.5;
  for (std::size_t v = 0; v < s.membrane.size(); ++v)
    ASSERT_LT(dot(s.membrane.force[v], s.membrane.position[v] - c), 0.0);
  // One face: the triangles of the top face z = hi.z carry dp * 0.4 * 0.08 along -z.
  Vec3 top;
  const MembraneState& m = s.membrane;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const Vec3 &a = m.position[m.triangles[3 * t]], &b = m.position[m.triangles[3 * t + 1]],
               &cc = m.position[m.triangles[3 * t + 2]];
    if (a.z == hi.z && b.z == hi.z && cc.z == hi.z) top -= area_vector(a, b, cc) * dp;
  }
  EXPECT_NEAR(top.z, -dp * 0.4 * 0.08, 1e-12 * dp * 0.4 * 0.08);
  EXPECT_NEAR(top.x, 0.0, 1e-12 * dp * 0.4 * 0.08);
  EXPECT_NEAR(top.y, 0.0, 1e-12 * dp * 0.4 * 0.08);
}

TEST(MembranePressure, FlatPatch_VertexForcesSumToDpTimesPatchArea) {
  const double dp = 1.8e5, l = 2.0e-3;
  State s;
  s.membrane = membrane_from_mesh(flat_patch(12, 10, l), kEm, kThickness, kRhoM);
  const double area = 12 * l * 10 * std::sqrt(3.0) / 2.0 * l;
  const Vec3 f = total_pressure_force(s, dp);
  EXPECT_NEAR(f.z, -dp * area, 1e-12 * dp * area);  // normals +z: pushed to -z
  EXPECT_NEAR(f.x, 0.0, 1e-12 * dp * area);
  EXPECT_NEAR(f.y, 0.0, 1e-12 * dp * area);
}

TEST(MembranePressure, Ramp_IsLinearFromInitialToTargetBetweenStartAndEndTimes) {
  const PressureRamp r{1.0e3, 9.0e4, 0.01, 0.02};
  EXPECT_EQ(r.at(0.0), 1.0e3);
  EXPECT_EQ(r.at(0.00999), 1.0e3);
  EXPECT_NEAR(r.at(0.02), 1.0e3 + 0.5 * 8.9e4, 1e-9);
  EXPECT_EQ(r.at(0.03), 9.0e4);
  EXPECT_EQ(r.at(1.0), 9.0e4);
  const PressureRamp step{0.0, 5.0e4, 0.1, 0.0};
  EXPECT_EQ(step.at(0.0999), 0.0);
  EXPECT_EQ(step.at(0.1), 5.0e4);
}
