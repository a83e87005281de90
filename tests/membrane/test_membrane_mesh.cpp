// Issue 4, items 1 and 2: the cuboid mesh (closed, outward, exact volume) and the spring net
// derived from it (k_e, lumped masses, time-step limit).
#include <gtest/gtest.h>

#include <map>

#include "tests/membrane/membrane_fixtures.hpp"

using namespace granbeam;
using namespace granbeam::membrane_test;

namespace {

struct Box {
  Vec3 lo, hi;
  double edge;
};

const Box kBoxes[] = {
    {{0.0, -0.04, -0.02}, {0.40, 0.04, 0.02}, 2.35e-3},   // paper beam, one mean grain radius
    {{0.1, 0.2, 0.3}, {0.113, 0.207, 0.321}, 1.0e-3},     // odd sizes, longest axis z
    {{-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01}, 3.0e-3},  // a cube, coarse
};

}  // namespace

TEST(MembraneMesh, Cuboid_IsClosedOutwardOriented_AndEnclosesItsNominalVolumeTo1e12) {
  for (const Box& b : kBoxes) {
    const TriangleMesh mesh = cuboid_mesh(b.lo, b.hi, b.edge);
    const MembraneState m = membrane_from_mesh(mesh, kEm, kThickness, kRhoM);
    // Closed and consistently oriented: every directed edge once, and its reverse once.
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
      for (int k = 0; k < 3; ++k)
        ++directed[{m.triangles[3 * t + k], m.triangles[3 * t + (k + 1) % 3]}];
    for (const auto& [e, n] : directed) {
      ASSERT_EQ(n, 1) << "edge " << e.first << "-" << e.second << " used twice in one direction";
      ASSERT_EQ(directed.count({e.second, e.first}), 1u)
          << "boundary edge " << e.first << "-" << e.second;
    }
    EXPECT_EQ(directed.size(), 2 * m.edge_count());  // two triangles per edge
    // A closed genus-0 surface: V - E + F = 2.
    EXPECT_EQ(static_cast<long>(m.size()) - static_cast<long>(m.edge_count()) +
                  static_cast<long>(m.triangle_count()),
              2);
    // Outward normals: on a box every triangle's normal points away from the centre.
    const Vec3 centre = (b.lo + b.hi) * 0.5;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const Vec3 &x0 = m.position[m.triangles[3 * t]], &x1 = m.position[m.triangles[3 * t + 1]],
                 &x2 = m.position[m.triangles[3 * t + 2]];
      ASSERT_GT(dot(area_vector(x0, x1, x2), (x0 + x1 + x2) * (1.0 / 3.0) - centre), 0.0) << t;
    }
    const Vec3 s = b.hi - b.lo;
    const double nominal = s.x * s.y * s.z;
    EXPECT_NEAR(enclosed_volume(m.position, m.triangles), nominal, 1e-12 * nominal);
    // Every vertex lies on the box surface.
    for (const Vec3& x : m.position) {
      const double d = std::min(
          {x.x - b.lo.x, b.hi.x - x.x, x.y - b.lo.y, b.hi.y - x.y, x.z - b.lo.z, b.hi.z - x.z});
      ASSERT_EQ(d, 0.0);
    }
    // Near-equilateral: edges within [0.38, 1.25] of the target. The shortest are the half
    // edges at the row ends of the end faces, 0.5 (sqrt(3)/2) l up to the rounding of row counts.
    const MeshQuality q = mesh_quality(m);
    std::printf(
        "cuboid %.4g x %.4g x %.4g m, edge %.3g m: %zu vertices, %zu edges, %zu triangles, "
        "edges %.4g..%.4g m (min/max %.3f)\n",
        s.x, s.y, s.z, b.edge, q.vertices, q.edges, q.triangles, q.min_edge, q.max_edge,
        q.edge_ratio());
    EXPECT_GE(q.min_edge, 0.38 * b.edge);
    EXPECT_LE(q.max_edge, 1.25 * b.edge);
    EXPECT_GE(q.edge_ratio(), 0.35);
  }
}

TEST(MembraneMesh, EquilateralNet_HasSpringConstantSqrt3Over2EmT_AndLumpedMassTwoTrianglesEach) {
  const double l = 2.0e-3;
  const MembraneState m = membrane_from_mesh(flat_patch(10, 10, l), kEm, kThickness, kRhoM);
  const double k_eq = std::sqrt(3.0) / 2.0 * kEm * kThickness;
  const double a_tri = std::sqrt(3.0) / 4.0 * l * l;
  std::size_t interior_edges = 0, interior_vertices = 0;
  std::vector<int> valence(m.size(), 0);
  for (std::size_t e = 0; e < m.edge_count(); ++e)
    ++valence[m.edges[2 * e]], ++valence[m.edges[2 * e + 1]];
  for (std::size_t e = 0; e < m.edge_count(); ++e) {
    const std::uint32_t a = m.edges[2 * e], b = m.edges[2 * e + 1];
    if (valence[a] == 6 && valence[b] == 6 && std::abs(m.rest_length[e] - l) < 1e-12 * l) {
      EXPECT_NEAR(m.stiffness[e], k_eq, 1e-12 * k_eq);
      ++interior_edges;
    }
  }
  for (std::size_t v = 0; v < m.size(); ++v) {
    const Vec3 x = m.position[v];
    if (x.x > 1.5 * l && x.x < 8.5 * l && x.y > l && x.y < 7.5 * l) {
      EXPECT_NEAR(m.mass[v], 6.0 * a_tri * kThickness * kRhoM / 3.0, 1e-12 * m.mass[v]);
      ++interior_vertices;
    }
  }
  EXPECT_GT(interior_edges, 100u);
  EXPECT_GT(interior_vertices, 30u);
  // Total mass = area t rho exactly (the lumped masses partition the triangles).
  double total = 0.0;
  for (double mv : m.mass) total += mv;
  const double area = 10 * l * 10 * (std::sqrt(3.0) / 2.0) * l;
  EXPECT_NEAR(total, area * kThickness * kRhoM, 1e-12 * total);
}

TEST(MembraneMesh, TimeStepLimit_IsPointTwoOverOmegaMax_OfTheStiffestLightestVertex) {
  const double l = 2.0e-3;
  State s;
  s.membrane = membrane_from_mesh(flat_patch(8, 8, l), kEm, kThickness, kRhoM);
  MembraneEdgeSprings springs(0.15);
  const auto limits = springs.stability_limits(s);
  ASSERT_EQ(limits.size(), 1u);
  // Interior vertex of the regular net: omega_max = sqrt(6 k / m_v) (docs/physics.md).
  const double k_eq = std::sqrt(3.0) / 2.0 * kEm * kThickness;
  const double m_v = 2.0 * std::sqrt(3.0) / 4.0 * l * l * kThickness * kRhoM;
  const double dt_regular = 0.2 / std::sqrt(6.0 * k_eq / m_v);
  // The boundary vertices (half triangles) are lighter per stiffness, so they bind, but by less
  // than a factor 2.
  EXPECT_LE(limits[0].dt_max, dt_regular * (1.0 + 1e-12));
  EXPECT_GE(limits[0].dt_max, 0.5 * dt_regular);
  EXPECT_EQ(limits[0].dt_auto, limits[0].dt_max);
  // Fixing every vertex removes the limit (nothing moves).
  fix_vertices_in_box(s.membrane, {-1, -1, -1}, {1, 1, 1});
  EXPECT_TRUE(springs.stability_limits(s).empty());
}
