// Bit-identical results for any OpenMP thread count (fixed summation order, no atomics).
// Runs serially under ctest: a 2-thread team sharing cores with other tests only measures noise.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

#include "tests/common.hpp"

using namespace granbeam;

namespace {

struct Snapshot {
  std::vector<Vec3> x, v, w;
  std::vector<Vec3> springs;
};

Snapshot run_with_threads(int threads, long steps) {
  omp_set_num_threads(threads);
  Scene s = test_support::load_validation("settling_column.toml");
  Simulation& sim = test_support::start(s);
  for (long k = 0; k < steps; ++k) sim.step();
  omp_set_num_threads(1);
  const State& st = sim.state();
  Snapshot out{st.particles.position, st.particles.velocity, st.particles.angular_velocity,
               st.pair_history.spring};
  for (const auto& h : st.plane_history)
    out.springs.insert(out.springs.end(), h.spring.begin(), h.spring.end());
  return out;
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

}  // namespace

TEST(Determinism, OneAndTwoThreads_GiveBitIdenticalTrajectories) {
  const long steps = 10000;
  const Snapshot one = run_with_threads(1, steps);
  const Snapshot two = run_with_threads(2, steps);
  EXPECT_TRUE(same_bits(one.x, two.x));
  EXPECT_TRUE(same_bits(one.v, two.v));
  EXPECT_TRUE(same_bits(one.w, two.w));
  EXPECT_TRUE(same_bits(one.springs, two.springs));
  // The run is not trivial: grains moved, rotated and carry tangential springs.
  std::size_t active = 0;
  for (const Vec3& sp : one.springs) active += sp != Vec3{};
  EXPECT_GT(active, 100u);
}
