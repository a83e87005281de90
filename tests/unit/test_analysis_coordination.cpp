// Contact numbers, rattler removal and force-per-contact statistics (analysis/coordination.hpp).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "analysis/coordination.hpp"

using namespace granbeam;
using namespace granbeam::analysis;

TEST(AnalysisCoordination, FccLattice_InteriorParticlesHaveTwelveContacts) {
  // Cubic cell a = 1 with 4 sites; nearest neighbours at a/sqrt2, radii overlapping by 1e-6.
  const int cells = 5;
  const double a = 1.0, r = a / (2.0 * std::sqrt(2.0)) * (1.0 + 1e-6);
  const Vec3 basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::vector<Vec3> x;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int k = 0; k < cells; ++k)
        for (const Vec3& b : basis) x.push_back(Vec3{1.0 * i, 1.0 * j, 1.0 * k} + b);
  const std::vector<double> radius(x.size(), r);
  const auto contacts = find_contacts(x, radius);
  const Coordination c = coordination(x.size(), contacts, {});
  int interior = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const Vec3& p = x[k];
    const bool inside = p.x >= 1 && p.x <= cells - 2 && p.y >= 1 && p.y <= cells - 2 && p.z >= 1 &&
                        p.z <= cells - 2;
    if (!inside) continue;
    ++interior;
    EXPECT_EQ(c.contact_count[k], 12) << "site " << k;
    EXPECT_EQ(c.rattler[k], 0);
  }
  EXPECT_EQ(interior, 27 + 3 * 12);  // sites with every coordinate in [1, 3]
  EXPECT_LT(c.z, 12.0);              // surface sites have fewer
  // Lattice without overlap (radii 1e-6 short): no contacts at all.
  const std::vector<double> short_radius(x.size(), r / (1.0 + 1e-6) * (1.0 - 1e-6));
  EXPECT_TRUE(find_contacts(x, short_radius).empty());
}

TEST(AnalysisCoordination, RattlerRemoval_IsIterated) {
  // 0..4: complete graph (4 contacts each). 5 touches 0, 1, 2 and 6; 6 touches 5, 0, 1.
  // 6 (3 contacts) is a rattler; removing it leaves 5 with 3: a rattler only by iteration.
  std::vector<ContactPair> c;
  for (std::uint32_t i = 0; i < 5; ++i)
    for (std::uint32_t j = i + 1; j < 5; ++j) c.emplace_back(i, j);
  c.insert(c.end(), {{0, 5}, {1, 5}, {2, 5}, {5, 6}, {0, 6}, {1, 6}});
  const Coordination z = coordination(7, c, {});
  EXPECT_EQ(z.rattlers, 2u);
  EXPECT_EQ(z.rattler[5], 1);
  EXPECT_EQ(z.rattler[6], 1);
  EXPECT_DOUBLE_EQ(z.z, 2.0 * 16 / 7);
  EXPECT_DOUBLE_EQ(z.z_without_rattlers, 4.0);  // the complete graph K5
  // One wall contact keeps 6 (3 + 1 = 4) and then 5 (4 particle contacts).
  const Coordination w = coordination(7, c, {0, 0, 0, 0, 0, 0, 1});
  EXPECT_EQ(w.rattlers, 0u);
  EXPECT_EQ(w.wall_contacts, 1u);
  EXPECT_DOUBLE_EQ(w.z_wall, 1.0 / 7);
  EXPECT_DOUBLE_EQ(w.z_without_rattlers, 2.0 * 16 / 7);
}

TEST(AnalysisCoordination, PlaneContacts_CountOverlapsOnly) {
  const std::vector<Vec3> x = {{0, 0, 0.9}, {0, 0, 1.1}, {0, 0, 5.0}};
  const std::vector<double> r = {1.0, 1.0, 1.0};
  // Floor z = 0 (normal +z) and ceiling z = 5.5 (normal -z).
  const auto n = plane_contact_counts(x, r, {{0, 0, 0}, {0, 0, 5.5}}, {{0, 0, 1}, {0, 0, -1}});
  EXPECT_EQ(n, (std::vector<int>{1, 0, 1}));
}

TEST(AnalysisCoordination, ContactForceStats_MatchHandValues) {
  // mu = 0.5: contact 0 at the Coulomb limit, 1 at 0.96 of it, 2 at 0.5 of it.
  const auto s = contact_force_stats({2.0, 1.0, 4.0}, {1.0, 0.48, 1.0}, 0.5);
  EXPECT_EQ(s.contacts, 3u);
  EXPECT_DOUBLE_EQ(s.mean_normal, 7.0 / 3);
  EXPECT_DOUBLE_EQ(s.mean_tangential, 2.48 / 3);
  EXPECT_DOUBLE_EQ(s.mean_force,
                   (std::hypot(2.0, 1.0) + std::hypot(1.0, 0.48) + std::hypot(4.0, 1.0)) / 3);
  EXPECT_DOUBLE_EQ(s.coulomb_fraction, 2.0 / 3);
}

// A flat n x n grid of squares split into two triangles each, in the plane z = z0 (or x = 0
// when `wall`), appended to vertex/triangle lists.
static void add_sheet(std::vector<Vec3>& v, std::vector<std::array<std::uint32_t, 3>>& t, int n,
                      double size, bool wall) {
  const auto base = static_cast<std::uint32_t>(v.size());
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double a = size * i / n, b = size * j / n - 0.5 * size;
      v.push_back(wall ? Vec3{0.0, b, a} : Vec3{a, b, 0.0});
    }
  auto id = [&](int i, int j) { return base + static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
}

TEST(AnalysisCoordination, MembraneContacts_OneLocalMinimumPerFaceTouched) {
  std::vector<Vec3> v;
  std::vector<std::array<std::uint32_t, 3>> t;
  add_sheet(v, t, 8, 4.0, false);  // floor z = 0 over x in [0, 4], y in [-2, 2], edges 0.5
  // On a flat sheet a grain pressed into it touches many triangles (edge 0.5 < R = 1) but has one
  // contact wherever its foot point lies: inside a triangle, on a diagonal, on a grid vertex.
  const std::vector<Vec3> flat = {
      {1.3, 0.1, 0.6}, {1.25, 0.25, 0.6}, {1.5, 0.0, 0.6}, {2.0, 0.0, 1.2}};
  const std::vector<double> r(flat.size(), 1.0);
  EXPECT_EQ(membrane_contact_counts(flat, r, v, t), (std::vector<int>{1, 1, 1, 0}));
  // A grain in the corner between the floor and a wall x = 0 touches both faces: two contacts.
  add_sheet(v, t, 8, 4.0, true);
  const std::vector<Vec3> corner = {{0.6, 0.1, 0.7}, {2.0, 0.0, 0.7}};
  EXPECT_EQ(membrane_contact_counts(corner, {1.0, 1.0}, v, t), (std::vector<int>{2, 1}));
}
