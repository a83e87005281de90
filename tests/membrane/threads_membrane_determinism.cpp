// Bit-identical membrane runs for any OpenMP thread count (runs serially under ctest).
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

#include "tests/common.hpp"
#include "tests/membrane/membrane_packing.hpp"

using namespace granbeam;

namespace {

State run_with_threads(int threads) {
  omp_set_num_threads(threads);
  // The mold scene: grains, membrane, pressure ramp and six servo planes on the vertices.
  membrane_test::PackingOptions o;
  o.mold = true;
  o.dp_target = 9.0e4;
  o.ramp_time = 1.0e-3;
  Scene s = test_support::scene_from(membrane_test::packing_scene(o));
  Simulation& sim = test_support::start(s);
  for (int k = 0; k < 600; ++k) sim.step();
  omp_set_num_threads(1);
  return sim.state();
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

}  // namespace

TEST(MembraneDeterminism, OneTwoAndThreeThreads_GiveBitIdenticalGrainsMembraneAndSprings) {
  // One thread adds the membrane forces straight to the vertices, several through the vertex
  // lists (VertexIncidence) with work split by thread count: all in the same order.
  const State one = run_with_threads(1);
  for (int threads : {2, 3}) {
    const State other = run_with_threads(threads);
    EXPECT_TRUE(same_bits(one.particles.position, other.particles.position)) << threads;
    EXPECT_TRUE(same_bits(one.particles.velocity, other.particles.velocity)) << threads;
    EXPECT_TRUE(same_bits(one.membrane.position, other.membrane.position)) << threads;
    EXPECT_TRUE(same_bits(one.membrane.velocity, other.membrane.velocity)) << threads;
    EXPECT_TRUE(same_bits(one.membrane.contact_spring, other.membrane.contact_spring)) << threads;
    EXPECT_EQ(one.membrane.contact_particle, other.membrane.contact_particle) << threads;
  }
  EXPECT_GT(one.membrane.contact_spring.size(), 20u);  // grains touch the membrane
}
