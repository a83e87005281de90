// Neighbour search correctness (sim/neighbors/neighbor_list.*).
#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <utility>

#include "sim/core/rng.hpp"
#include "sim/neighbors/neighbor_list.hpp"
#include "tests/common.hpp"

using namespace granbeam;

namespace {

std::set<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const ParticleArrays& p,
                                                                    double extra) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double c = p.radius[i] + p.radius[j] + extra;
      if (norm2(p.position[i] - p.position[j]) < c * c) out.insert({i, j});
    }
  return out;
}

std::set<std::pair<std::uint32_t, std::uint32_t>> listed_pairs(const NeighborList& nl) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t k = 0; k < nl.pair_count(); ++k) out.insert({nl.owner()[k], nl.partner()[k]});
  return out;
}

}  // namespace

TEST(NeighborList, Build_FindsExactlyTheBruteForcePairsWithinCutoff_Polydisperse) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Rng rng(seed);
    ParticleArrays p;
    // Radii spanning a factor 8, overlaps allowed, clustered and sparse regions.
    for (int i = 0; i < 2000; ++i) {
      const double spread = i < 1000 ? 0.02 : 0.1;
      p.add({rng.uniform(0, spread), rng.uniform(0, spread), rng.uniform(0, spread)}, {}, {},
            rng.uniform(0.25e-3, 2e-3), 2000.0, 0);
    }
    const double skin = 0.3e-3;
    NeighborList nl(skin);
    nl.build(p);
    EXPECT_EQ(listed_pairs(nl), brute_force_pairs(p, skin)) << "seed " << seed;
    // Reverse index: every pair appears exactly once under its partner, in ascending order.
    std::size_t total = 0;
    for (std::size_t j = 0; j < p.size(); ++j) {
      for (std::uint32_t m = nl.reverse_offset()[j]; m < nl.reverse_offset()[j + 1]; ++m) {
        EXPECT_EQ(nl.partner()[nl.reverse_pair()[m]], j);
        if (m > nl.reverse_offset()[j]) {
          EXPECT_LT(nl.reverse_pair()[m - 1], nl.reverse_pair()[m]);
        }
        ++total;
      }
    }
    EXPECT_EQ(total, nl.pair_count());
  }
}

TEST(NeighborList, AcrossRebuilds_EveryTouchingPairIsListed) {
  Scene s = test_support::load_validation(
      "free_granular_gas.toml",
      {"particles.random.radius=[0.5e-3, 3.0e-3]", "particles.random.random_speed=3.0"});
  Simulation& sim = test_support::start(s);
  const ParticleArrays& p = sim.state().particles;
  std::size_t checked_contacts = 0;
  for (int k = 0; k < 3000; ++k) {
    sim.step();
    if (k % 50 != 0) continue;
    const auto listed = listed_pairs(sim.workspace().neighbors);
    for (const auto& pr : brute_force_pairs(p, 0.0)) {
      EXPECT_TRUE(listed.count(pr)) << "pair " << pr.first << "," << pr.second << " at step " << k;
      ++checked_contacts;
    }
  }
  EXPECT_GT(sim.neighbor_builds(), 3u);
  EXPECT_GT(checked_contacts, 100u);
}
