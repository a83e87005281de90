// Radical Voronoi volumes and local volume fractions, in a box and in a membrane
// (analysis/voronoi.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "analysis/voronoi.hpp"
#include "sim/membrane/membrane_mesh.hpp"
#include "tests/unit/analysis_fixtures.hpp"

using namespace granbeam;
using namespace granbeam::analysis;

TEST(AnalysisVoronoi, CellVolumes_SumToContainerVolume) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0), r(0.0166, 0.0184);
  const Vec3 lo{-0.2, -0.02, -0.04}, hi{0.2, 0.02, 0.04};  // the paper's beam, m
  std::vector<Vec3> x(1500);
  std::vector<double> rad(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    x[k] = {lo.x + 0.4 * u(rng), lo.y + 0.04 * u(rng), lo.z + 0.08 * u(rng)};
    rad[k] = r(rng) / 10;
  }
  const VoronoiVolumes v = radical_voronoi(x, rad, lo, hi);
  EXPECT_NEAR(v.total_volume, v.container_volume, 1e-10 * v.container_volume);
  EXPECT_DOUBLE_EQ(v.container_volume, 0.4 * 0.04 * 0.08);
}

TEST(AnalysisVoronoi, SimpleCubicLattice_HasPiOverSixEverywhere) {
  const int n = 6;
  const double a = 0.0047, rad = a / 2;
  std::vector<Vec3> x;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) x.push_back({a * i, a * j, a * k});
  const Vec3 lo{-a / 2, -a / 2, -a / 2}, hi{(n - 0.5) * a, (n - 0.5) * a, (n - 0.5) * a};
  const VoronoiVolumes v = radical_voronoi(x, std::vector<double>(x.size(), rad), lo, hi);
  std::size_t boundary = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    EXPECT_NEAR(v.cell_volume[k], a * a * a, 1e-10 * a * a * a);
    EXPECT_NEAR(v.volume_fraction[k], std::numbers::pi / 6, 1e-10);
    boundary += v.on_boundary[k];
  }
  EXPECT_EQ(boundary, static_cast<std::size_t>(n * n * n - (n - 2) * (n - 2) * (n - 2)));
  EXPECT_NEAR(v.total_volume, v.container_volume, 1e-10 * v.container_volume);
}

TEST(AnalysisVoronoi, ParticleOutsideContainer_IsRejected) {
  EXPECT_THROW(radical_voronoi({{2, 0, 0}}, {0.1}, {0, 0, 0}, {1, 1, 1}), std::invalid_argument);
}

namespace {
// Triangles of a cuboid membrane (sim/membrane/membrane_mesh.hpp) as the analyses read them.
void box_membrane(const Vec3& lo, const Vec3& hi, double edge, std::vector<Vec3>& vertex,
                  std::vector<std::array<std::uint32_t, 3>>& triangle) {
  const TriangleMesh m = cuboid_mesh(lo, hi, edge);
  vertex = m.vertices;
  triangle.clear();
  for (std::size_t t = 0; t < m.triangle_count(); ++t)
    triangle.push_back({m.triangles[3 * t], m.triangles[3 * t + 1], m.triangles[3 * t + 2]});
}
}  // namespace

TEST(AnalysisVoronoi, CubicLatticeInBoxMembrane_GivesPhiExactlyAndFlagsTheOuterLayer) {
  // 5^3 grains of radius 0.4 at unit spacing; the membrane's faces half a spacing outside the
  // outer centres, so every cell is a unit cube: phi = (4/3) pi 0.4^3 exactly.
  const auto x = test_support::cubic_lattice(5, 1.0);
  const std::vector<double> r(x.size(), 0.4);
  std::vector<Vec3> mv;
  std::vector<std::array<std::uint32_t, 3>> mt;
  box_membrane({-0.5, -0.5, -0.5}, {4.5, 4.5, 4.5}, 0.5, mv, mt);
  const VoronoiVolumes v = radical_voronoi_in_membrane(x, r, mv, mt, 1.2, 1.2);
  const double phi = 4.0 / 3.0 * std::numbers::pi * 0.064;
  std::size_t interior = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(v.cell_volume[i], 1.0, 1e-12) << "grain " << i;
    EXPECT_NEAR(v.volume_fraction[i], phi, 1e-12);
    const Vec3& p = x[i];
    const bool outer = std::min({p.x, p.y, p.z}) < 0.5 || std::max({p.x, p.y, p.z}) > 3.5;
    EXPECT_EQ(v.on_boundary[i], outer ? 1 : 0) << "grain " << i;
    interior += !outer;
  }
  EXPECT_EQ(interior, 27u);
  EXPECT_EQ(v.boundary_cells, 98u);
  EXPECT_EQ(v.box_cells, 0u);  // every boundary face is a membrane face
  EXPECT_NEAR(v.container_volume, 125.0, 1e-9);
  EXPECT_NEAR(v.total_volume, 125.0, 1e-9);
}

TEST(AnalysisVoronoi, MembraneWithGap_BoundsTheOuterCellsAtTheMembraneNotAtTheGrains) {
  // Faces a whole spacing outside the outer centres: face cells 1.5, edge cells 1.5^2, corner
  // cells 1.5^3; the centres' box grown by the radius (0.9 outward) would give 1.4, 1.96, 2.744.
  const auto x = test_support::cubic_lattice(4, 1.0);
  const std::vector<double> r(x.size(), 0.4);
  std::vector<Vec3> mv;
  std::vector<std::array<std::uint32_t, 3>> mt;
  box_membrane({-1, -1, -1}, {4, 4, 4}, 0.5, mv, mt);
  const VoronoiVolumes v = radical_voronoi_in_membrane(x, r, mv, mt, 1.2, 1.2);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec3& p = x[i];
    int faces = 0;
    for (double c : {p.x, p.y, p.z}) faces += (c < 0.5 || c > 2.5);
    EXPECT_NEAR(v.cell_volume[i], std::pow(1.5, faces), 1e-12) << "grain " << i;
  }
  EXPECT_NEAR(v.total_volume, 125.0, 1e-9);
}
