// Conservation laws of the integrator and the contact laws.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/cli.hpp"
#include "tests/common.hpp"

using namespace granbeam;

TEST(Conservation, ElasticGasInBox_ConservesEnergyOver1e5Steps) {
  Scene s = test_support::load_validation("elastic_gas_in_box.toml");
  Simulation& sim = test_support::start(s);
  const long steps = static_cast<long>(std::ceil(s.run.duration / sim.state().dt));
  ASSERT_GE(steps, 100000);
  const double e0 = sim.kinetic_energy() + sim.potential_energy();
  double worst = 0.0;
  for (long k = 1; k <= steps; ++k) {
    sim.step();
    if (k % 1000 == 0)
      worst = std::max(worst, std::abs(sim.kinetic_energy() + sim.potential_energy() - e0) / e0);
  }
  const double drift = std::abs(sim.kinetic_energy() + sim.potential_energy() - e0) / e0;
  EXPECT_LT(drift, 1e-4);
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(sim.neighbor_builds(), 1u);  // the gas moved through several list rebuilds
}

TEST(Conservation, FreeFrictionalGas_ConservesMomentumAndAngularMomentumToRoundOff) {
  Scene s = test_support::load_validation("free_granular_gas.toml");
  Simulation& sim = test_support::start(s);
  const ParticleArrays& p = sim.state().particles;
  auto totals = [&](Vec3& lin, Vec3& ang, double& lin_scale, double& ang_scale) {
    lin = ang = Vec3{};
    lin_scale = ang_scale = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 mv = p.velocity[i] * p.mass[i];
      lin += mv;
      ang += cross(p.position[i], mv) + p.angular_velocity[i] * (1.0 / p.inv_inertia[i]);
      lin_scale += norm(mv);
      ang_scale += norm(p.position[i]) * norm(mv);
    }
  };
  Vec3 l0, a0, l1, a1;
  double ls, as, ls1, as1;
  totals(l0, a0, ls, as);
  double dissipated = sim.kinetic_energy();
  const long steps = static_cast<long>(std::ceil(s.run.duration / sim.state().dt));
  for (long k = 0; k < steps; ++k) sim.step();
  totals(l1, a1, ls1, as1);
  dissipated -= sim.kinetic_energy();
  EXPECT_GT(dissipated, 0.0);  // collisions happened and dissipated energy
  // Round-off: a few ulps per step accumulated over the run.
  const double tol = 1e-13 * static_cast<double>(steps);
  EXPECT_LT(norm(l1 - l0), tol * ls) << norm(l1 - l0) / ls;
  EXPECT_LT(norm(a1 - a0), tol * as) << norm(a1 - a0) / as;
}

namespace {

// Steps a scene with the second half kick deferred (as the run driver does) or done at once;
// with deferral, looks at the state every `look_every` steps (which applies the pending kick).
State stepped(const std::string& scene, bool deferred, long steps, long look_every) {
  Scene s = load_scene_file(scene, {});
  Simulation& sim = test_support::start(s);
  sim.set_deferred_kicks(deferred);
  double ke = 0.0;
  for (long k = 1; k <= steps; ++k) {
    sim.step();
    if (deferred && k % look_every == 0) ke += sim.kinetic_energy();
  }
  EXPECT_TRUE(std::isfinite(ke));
  return sim.state();
}

}  // namespace

TEST(Conservation, DeferredHalfKicks_GiveTheBitsOfImmediateOnes) {
  // The run driver leaves each step's second half kick to the next step's drift pass: the same
  // operations on the same forces, so the same trajectory, whether or not the state is looked
  // at in between; with radius growth (the unfused drift) and without (the fused one).
  for (const char* scene : {"settling_column.toml", "elastic_gas_in_box.toml"}) {
    const std::string path = test_support::validation_scene(scene);
    const State now = stepped(path, false, 1500, 0);
    EXPECT_EQ(test_support::state_difference(now, stepped(path, true, 1500, 7)), "") << scene;
    EXPECT_EQ(test_support::state_difference(now, stepped(path, true, 1500, 1501)), "") << scene;
  }
}
