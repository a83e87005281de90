// The cycloidal velocity ramp of a cylinder wall (scene keys velocity_ramp_start and
// velocity_ramp_time; the rods of four-point bending start with it, docs/physics.md).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/boundaries/wall_geometry.hpp"
#include "sim/core/error.hpp"
#include "tests/common.hpp"

using namespace granbeam;

namespace {

constexpr double kV = 0.08, kT0 = 2.0e-4, kT = 1.0e-3, kZ0 = 0.05;

// One grain at rest far from one rod moving down at kV, with `ramp` (the rod's velocity ramp
// keys, or none) in its [[walls.cylinder]] table.
Scene rod_scene(double dt, double duration, const std::string& ramp) {
  return test_support::scene_from(fmt::format(R"(
[run]
duration = {}
dt = {}
[materials.grain]
density = 2000.0
youngs_modulus = 1.0e8
poisson_ratio = 0.245
[effects.contacts]
normal = "hertz_brilliantov"
tangential = "none"
[[walls.cylinder]]
point = [0.0, 0.0, {}]
axis = [0.0, 1.0, 0.0]
radius = 5.0e-3
velocity = [0.0, 0.0, {}]
{}material = "grain"
[[particles]]
position = [0.0, 0.0, 0.0]
radius = 2.0e-3
material = "grain"
)",
                                              duration, dt, kZ0, -kV, ramp));
}

// The rod ramps up to kV downwards over [kT0, kT0 + kT].
Scene ramp_scene(double dt) {
  return rod_scene(dt, 2.0e-3,
                   fmt::format("velocity_ramp_start = {}\nvelocity_ramp_time = {}\n", kT0, kT));
}

// The ramp's closed form: distance v T D(tau), velocity v S(tau).
double ramp_z(double t) {
  const double tau = (t - kT0) / kT;
  if (tau <= 0.0) return kZ0;
  const double d = tau >= 1.0 ? tau - 0.5
                              : 0.5 * tau * tau + (std::cos(2.0 * std::numbers::pi * tau) - 1.0) /
                                                      (4.0 * std::numbers::pi * std::numbers::pi);
  return kZ0 - kV * kT * d;
}

}  // namespace

TEST(WallRamp, CylinderFollowsTheCycloidalRampExactly_AtEveryStep) {
  Scene s = ramp_scene(1.0e-6);
  Simulation& sim = test_support::start(s);
  double max_err = 0.0, max_accel = 0.0, v_prev = 0.0;
  while (sim.state().time < 1.5e-3) {
    sim.step();
    const CylinderState& c = sim.state().cylinders[0];
    max_err = std::max(max_err, std::abs(c.point.z - ramp_z(sim.state().time)));
    max_accel = std::max(max_accel, std::abs(c.velocity.z - v_prev) / 1.0e-6);
    v_prev = c.velocity.z;
  }
  // Exact per step up to the round-off of summing 1500 increments of at most 8e-8 m to 0.05 m.
  EXPECT_LT(max_err, 1500 * 0.05 * 2.3e-16);
  EXPECT_DOUBLE_EQ(sim.state().cylinders[0].velocity.z, -kV);
  // The cycloid's largest acceleration is 2 v / T (at mid-ramp): no jump at either end.
  EXPECT_NEAR(max_accel, 2.0 * kV / kT, 1e-3 * 2.0 * kV / kT);
}

TEST(WallRamp, RampedPath_DoesNotDependOnTheTimeStep) {
  // The wall covers the ramp's exact distance over each step, so two step sizes agree at common
  // times to round-off, where integrating the velocity would differ by O(dt).
  Scene a = ramp_scene(1.0e-6), b = ramp_scene(4.0e-7);
  Simulation& sa = test_support::start(a);
  Simulation& sb = test_support::start(b);
  for (int k = 0; k < 1000; ++k) sa.step();
  for (int k = 0; k < 2500; ++k) sb.step();
  ASSERT_NEAR(sa.state().time, sb.state().time, 1e-15);
  EXPECT_NEAR(sa.state().cylinders[0].point.z, sb.state().cylinders[0].point.z, 1e-13);
  EXPECT_NEAR(sa.state().cylinders[0].point.z, ramp_z(sa.state().time), 1e-13);
}

// The rod moves down at kV from the start (no ramp).
Scene steady_rod_scene(double dt) {
  return rod_scene(dt, 4.0e-3, "");
}

TEST(WallRamp, ReversalStartedAtRunTime_FollowsTheCycloidThroughZeroAndEndsAtTheStartPoint) {
  // The cyclic bend's reversal (CylinderState::change): -kV to +kV over [kT0, kT0 + kT].
  // Closed form z = z(kT0) - kV (t - kT0) + 2 kV kT D(tau): at rest at mid-reversal (tau = 1/2)
  // after a further (1/4 + 1/pi^2) kV kT, back at z(kT0) at its end, then up at kV.
  Scene s = steady_rod_scene(1.0e-6);
  Simulation& sim = test_support::start(s);
  while (sim.state().time < kT0 - 1e-12) sim.step();
  const double z_start = sim.state().cylinders[0].point.z;
  sim.state().cylinders[0].change = {{0.0, 0.0, -kV}, {0.0, 0.0, kV}, {}, sim.state().time, kT};
  const double t_start = sim.state().time;
  auto closed_form = [&](double t) {
    const double tau = (t - t_start) / kT;
    const double d = tau >= 1.0 ? tau - 0.5
                                : 0.5 * tau * tau + (std::cos(2.0 * std::numbers::pi * tau) - 1.0) /
                                                        (4.0 * std::numbers::pi * std::numbers::pi);
    return z_start - kV * (t - t_start) + 2.0 * kV * kT * d;
  };
  double max_err = 0.0, max_accel = 0.0, v_prev = -kV, z_min = z_start;
  while (sim.state().time < t_start + 1.5 * kT) {
    sim.step();
    const CylinderState& c = sim.state().cylinders[0];
    max_err = std::max(max_err, std::abs(c.point.z - closed_form(sim.state().time)));
    max_accel = std::max(max_accel, std::abs(c.velocity.z - v_prev) / 1.0e-6);
    v_prev = c.velocity.z;
    z_min = std::min(z_min, c.point.z);
  }
  // Round-off of summing ~1500 steps of at most 8e-8 m to 0.05 m.
  EXPECT_LT(max_err, 1500 * 0.05 * 2.3e-16);
  EXPECT_NEAR(z_start - z_min, (0.25 + 1.0 / (std::numbers::pi * std::numbers::pi)) * kV * kT,
              kV * 1.0e-6);  // the lowest point, to one step of travel
  EXPECT_DOUBLE_EQ(sim.state().cylinders[0].velocity.z, kV);
  // The largest acceleration is 2 (2 kV) / kT at mid-reversal: no jump at either end.
  EXPECT_NEAR(max_accel, 4.0 * kV / kT, 1e-3 * 4.0 * kV / kT);
}

TEST(WallRamp, RampStartWithoutRampTime_IsRejectedNamingTheKey) {
  try {
    test_support::scene_from(R"(
[run]
duration = 1.0e-3
[materials.grain]
density = 2000.0
youngs_modulus = 1.0e8
poisson_ratio = 0.245
[effects.contacts]
normal = "hertz_brilliantov"
tangential = "none"
[[walls.cylinder]]
point = [0.0, 0.0, 0.05]
axis = [0.0, 1.0, 0.0]
radius = 5.0e-3
velocity = [0.0, 0.0, -0.1]
velocity_ramp_start = 1.0e-4
material = "grain"
[[particles]]
position = [0.0, 0.0, 0.0]
radius = 2.0e-3
material = "grain"
)");
    FAIL() << "accepted velocity_ramp_start without velocity_ramp_time";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("velocity_ramp_start"), std::string::npos) << e.what();
  }
}
