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

TEST(MembraneDeterminism, OneAndTwoThreads_GiveBitIdenticalGrainsMembraneAndSprings) {
  const State one = run_with_threads(1);
  const State two = run_with_threads(2);
  EXPECT_TRUE(same_bits(one.particles.position, two.particles.position));
  EXPECT_TRUE(same_bits(one.particles.velocity, two.particles.velocity));
  EXPECT_TRUE(same_bits(one.membrane.position, two.membrane.position));
  EXPECT_TRUE(same_bits(one.membrane.velocity, two.membrane.velocity));
  EXPECT_TRUE(same_bits(one.membrane.contact_spring, two.membrane.contact_spring));
  EXPECT_EQ(one.membrane.contact_particle, two.membrane.contact_particle);
  EXPECT_GT(one.membrane.contact_spring.size(), 20u);  // grains touch the membrane
}
