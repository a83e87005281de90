// The explicitly vectorised contact kernel gives exactly the bits of the scalar reference path.
#include <gtest/gtest.h>

#include "tests/cli.hpp"
#include "tests/common.hpp"

using namespace granbeam;
using namespace granbeam::test_support;

namespace {

State run_kernel(const std::string& scene, const std::string& kernel, long steps,
                 std::vector<std::string> sets = {}) {
  sets.push_back("effects.contacts.kernel=\"" + kernel + "\"");
  Scene s = load_scene_file(scene, sets);
  Simulation& sim = start(s);
  for (long k = 0; k < steps; ++k) sim.step();
  return sim.state();
}

}  // namespace

TEST(VectorizedKernel, DensePeerPacking_MatchesScalarReferenceBitForBit) {
  const std::string scene =
      std::string(GRANBEAM_SOURCE_DIR) + "/experiments/bench/dense_packing_10k.toml";
  const State a = run_kernel(scene, "vectorized", 300);
  const State b = run_kernel(scene, "scalar", 300);
  EXPECT_EQ(state_difference(a, b), "");
  std::size_t live = 0;
  for (const Vec3& sp : a.pair_history.spring) live += sp != Vec3{};
  EXPECT_GT(live, 20000u);  // most of the ~31k contacts carry a spring
}

TEST(VectorizedKernel, GrowingFrictionalColumn_MatchesScalarReferenceBitForBit) {
  // Radius growth: the kernel recomputes sqrt(R_eff) and m_eff each step instead of caching.
  const State a = run_kernel(validation_scene("settling_column.toml"), "vectorized", 3000);
  const State b = run_kernel(validation_scene("settling_column.toml"), "scalar", 3000);
  EXPECT_EQ(state_difference(a, b), "");
}

TEST(VectorizedKernel, FrictionlessGas_MatchesScalarReferenceBitForBit) {
  const State a = run_kernel(validation_scene("elastic_gas_in_box.toml"), "vectorized", 3000);
  const State b = run_kernel(validation_scene("elastic_gas_in_box.toml"), "scalar", 3000);
  EXPECT_EQ(state_difference(a, b), "");
}
