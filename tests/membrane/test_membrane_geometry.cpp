// Closest points on triangles (sim/membrane/membrane_geometry.hpp).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "sim/core/simd.hpp"
#include "sim/membrane/membrane_geometry.hpp"

using namespace granbeam;

// The vectorised closest point (V::kWidth triangles at once, what the contact loop uses) has the
// scalar reference's bits, weights and point, in each of the seven regions (three vertices,
// three edges, the face), on random triangles from equilateral to slivers.
TEST(MembraneGeometry, VectorClosestPoints_HaveTheScalarBits_InAllSevenRegions) {
  using V = simd::Vd;
  constexpr int W = V::kWidth;
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(-1.0, 1.0), st(-1.0, 2.0);
  auto bits = [](double d) { return std::bit_cast<std::uint64_t>(d); };
  std::map<std::string, int> regions;
  for (int group = 0; group < 4000; ++group) {
    std::vector<Vec3> x(3 * W);
    alignas(64) std::uint32_t ia[W], ib[W], ic[W];
    const Vec3 p{u(rng) * 1e-3, u(rng) * 1e-3, u(rng) * 1e-3};
    for (int l = 0; l < W; ++l) {
      const double sliver = group % 5 == 0 ? 1e-3 : 1.0;  // every fifth group: thin triangles
      const Vec3 a{u(rng) * 1e-3, u(rng) * 1e-3, u(rng) * 1e-3};
      const Vec3 ab{u(rng) * 2e-3, u(rng) * 2e-3, u(rng) * 2e-3};
      const Vec3 ac = ab * st(rng) + Vec3{u(rng), u(rng), u(rng)} * (2e-3 * sliver);
      // Place p over the triangle's plane at (s, t) in units of its edges, out of plane by h.
      const Vec3 n = normalized(cross(ab, ac));
      const Vec3 q = a + ab * st(rng) + ac * st(rng) + n * (u(rng) * 1e-3);
      const Vec3 shift = p - q;  // move the triangle so that p sits at q
      x[3 * l] = a + shift, x[3 * l + 1] = a + ab + shift, x[3 * l + 2] = a + ac + shift;
      ia[l] = 3 * l, ib[l] = 3 * l + 1, ic[l] = 3 * l + 2;
    }
    const TrianglePoints<V> r =
        closest_points_on_triangles(V(p.x), V(p.y), V(p.z), &x.data()->x, ia, ib, ic);
    for (int l = 0; l < W; ++l) {
      const TrianglePoint s = closest_point_on_triangle(p, x[3 * l], x[3 * l + 1], x[3 * l + 2]);
      ASSERT_EQ(bits(r.w0.lane(l)), bits(s.w[0])) << "group " << group << " lane " << l;
      ASSERT_EQ(bits(r.w1.lane(l)), bits(s.w[1])) << "group " << group << " lane " << l;
      ASSERT_EQ(bits(r.w2.lane(l)), bits(s.w[2])) << "group " << group << " lane " << l;
      ASSERT_EQ(bits(r.x.lane(l)), bits(s.point.x)) << "group " << group << " lane " << l;
      ASSERT_EQ(bits(r.y.lane(l)), bits(s.point.y)) << "group " << group << " lane " << l;
      ASSERT_EQ(bits(r.z.lane(l)), bits(s.point.z)) << "group " << group << " lane " << l;
      const int zeros = (s.w[0] == 0.0) + (s.w[1] == 0.0) + (s.w[2] == 0.0);
      std::string key = zeros == 0 ? "face" : (zeros == 1 ? "edge" : "vertex");
      for (int j = 0; j < 3; ++j)
        if (s.w[j] != 0.0 && zeros > 0) key += static_cast<char>('a' + j);
      ++regions[key];
    }
  }
  for (const char* key : {"face", "edgeab", "edgeac", "edgebc", "vertexa", "vertexb", "vertexc"})
    EXPECT_GT(regions[key], 100) << key;
}
