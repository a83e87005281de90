// Radical Voronoi volumes and local volume fractions (analysis/voronoi.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "analysis/voronoi.hpp"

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
