// The effects' registry (sim/effects/effects_scene.cpp) and its worked example, gravity.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "sim/effects/effects_scene.hpp"
#include "sim/engine/step_fusion.hpp"
#include "sim/scene/scene.hpp"
#include "tests/common.hpp"

using namespace granbeam;

TEST(EffectReaders, EveryRegisteredTable_HasASectionInTheSceneFormat) {
  std::ifstream in(std::string(GRANBEAM_SOURCE_DIR) + "/docs/scene-format.md");
  const std::string doc(std::istreambuf_iterator<char>(in), {});
  ASSERT_FALSE(doc.empty());
  ASSERT_GE(effect_readers().size(), 4u);
  for (const EffectReader& r : effect_readers())
    EXPECT_NE(doc.find(fmt::format("### `[effects.{}]`", r.table)), std::string::npos)
        << "docs/scene-format.md has no section for [effects." << r.table << "]";
}

TEST(EffectReaders, ASceneListing_GravityAndDamping_GetsThemInRegistryOrderAndNothingElse) {
  const std::string base = test_support::one_grain_scene();
  // Listed in the file in the other order: the registry's order is the summation order.
  Scene both = load_scene_text(
      base + "[effects.background_damping]\nrate = 1.0\n[effects.gravity]\n", "both.toml");
  EXPECT_EQ(both.effect_names, (std::vector<std::string>{"gravity", "background_damping"}));
  Scene none = load_scene_text(base, "none.toml");
  EXPECT_TRUE(none.effect_names.empty());
}

// Velocity Verlet integrates a constant acceleration exactly: after n steps of dt,
// z = z0 + w0 t - g t^2 / 2 and w = w0 - g t, t = n dt, up to rounding (a few ulps per step).
TEST(Gravity, FreeFall_IsExactForVelocityVerlet) {
  const double g = 9.81, dt = 1.0e-3, z0 = 1.0, w0 = 2.0, u0 = 0.1;
  const std::string scene = fmt::format(R"(
[run]
duration = 1.0
dt = {}
[materials.grain]
[[particles]]
material = "grain"
position = [0.0, 0.0, {}]
velocity = [{}, 0.0, {}]
radius = 1.0e-3
[effects.gravity]
acceleration = [0.0, 0.0, {}]
)",
                                        dt, z0, u0, w0, -g);
  Scene s = load_scene_text(scene, "fall.toml");
  s.simulation->initialize(s.run.dt, s.run.dt_override);
  Simulation& sim = *s.simulation;
  const int n = 1000;
  for (int k = 0; k < n; ++k) sim.step();
  const double t = n * dt;
  const ParticleArrays& p = sim.state().particles;
  const double eps = std::numeric_limits<double>::epsilon();
  // Each step rounds a few times in a position of order z0 + w0 t: the error grows at most
  // linearly in n.
  const double tol = 4.0 * n * eps * (z0 + w0 * t + g * t * t);
  EXPECT_NEAR(p.position[0].z, z0 + w0 * t - 0.5 * g * t * t, tol);
  EXPECT_NEAR(p.velocity[0].z, w0 - g * t, 4.0 * n * eps * (w0 + g * t));
  EXPECT_NEAR(p.position[0].x, u0 * t, 4.0 * n * eps * u0 * t);
  EXPECT_EQ(p.velocity[0].x, u0);  // no force along x: the velocity is never rounded
}

// The drift's fused work (position rows, motion reference, assigned forces) is a capability of
// the grain-pair contact effect only; every other effect is a plain Effect.
TEST(StepFusion, OnlyTheGrainPairContactEffect_HasTheCapability) {
  Scene s = load_scene_file(
      std::string(GRANBEAM_SOURCE_DIR) + "/experiments/validation/elastic_gas_in_box.toml",
      {"materials.grain.friction=0.3"});
  Scene more = load_scene_text(test_support::one_grain_scene() +
                                   "[effects.gravity]\n[effects.background_damping]\nrate = 1.0\n",
                               "plain.toml");
  std::size_t fused = 0, effects = 0;
  for (const Scene* sc : {&s, &more})
    for (const auto& e : sc->simulation->effects()) {
      ++effects;
      const bool has = dynamic_cast<const StepFusion*>(e.get()) != nullptr;
      EXPECT_EQ(has, e->name() == "contacts") << e->name();
      fused += has;
    }
  EXPECT_EQ(fused, 1u);
  EXPECT_GE(effects, 4u);  // contacts, the box's walls, gravity, damping
}
