// Contacts of grains with rigid walls (sim/boundaries/wall_contacts.hpp): frictional contact with
// planes (oblique impacts and a sphere on an incline), and the cycloidal velocity ramp of a
// cylinder wall (scene keys velocity_ramp_start and velocity_ramp_time; the rods of four-point
// bending start with it, docs/physics.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sim/boundaries/wall_geometry.hpp"
#include "sim/core/error.hpp"
#include "tests/common.hpp"

using namespace granbeam;
using test_support::vec;

namespace {

constexpr double kR = 2.5e-3, kE = 1.0e8, kNu = 0.245, kRho = 2000.0;

struct Impact {
  Vec3 v_before, v_after, w_after;
  bool slipped_always = true, never_slipped = true;
};

Impact impact(double vn, double vt, const std::vector<std::string>& extra) {
  std::vector<std::string> sets{"particles.0.position=" + vec(0, 0, kR + 1e-7),
                                "particles.0.velocity=" + vec(vt, 0, -vn)};
  sets.insert(sets.end(), extra.begin(), extra.end());
  Scene s = test_support::load_validation("oblique_impact.toml", sets);
  Simulation& sim = test_support::start(s);
  const ParticleArrays& p = sim.state().particles;
  Impact r;
  r.v_before = p.velocity[0];
  bool touched = false;
  for (long k = 0; k < 5000000; ++k) {
    sim.step();
    const bool in_contact = p.position[0].z < kR;
    if (in_contact) {
      touched = true;
      // Slip test: |F_t| at the Coulomb cap (to 1e-9) or below it.
      const Vec3 f = sim.state().planes[0].force * -1.0;
      const double fn = f.z, ft = std::hypot(f.x, f.y);
      const double mu = s.materials.pair(0, 0).friction;
      if (fn > 0.0) {
        if (ft < mu * fn * (1 - 1e-9))
          r.slipped_always = false;
        else
          r.never_slipped = false;
      }
    }
    if (touched && !in_contact) break;
  }
  r.v_after = p.velocity[0];
  r.w_after = p.angular_velocity[0];
  return r;
}

}  // namespace

TEST(ObliqueImpact, SlidingRegime_TangentialImpulseIsMuTimesNormalImpulse) {
  const double vn = 0.1, vt = 0.5, mu = 0.3;
  const Impact r = impact(vn, vt, {});
  ASSERT_TRUE(r.slipped_always);
  const double e = r.v_after.z / vn;
  EXPECT_GT(e, 0.8);
  const double dvt = vt - r.v_after.x;
  EXPECT_NEAR(dvt, mu * (1.0 + e) * vn, 1e-3 * mu * (1.0 + e) * vn);
  // Spin about -y for a ball moving in +x on a floor: omega_y = 5 dv_t / (2R); the lever arm
  // R - xi/2 differs from R by < 0.3% at this speed.
  EXPECT_NEAR(r.w_after.y, 5.0 * dvt / (2.0 * kR), 0.005 * 5.0 * dvt / (2.0 * kR));
  EXPECT_NEAR(r.v_after.y, 0.0, 1e-15);
}

// Reduced model of the same contact (normal Hertz + 1D tangential spring, translation and spin),
// integrated with RK4 at a very fine step; no Coulomb cap (sticking) and no damping.
double sticking_reference_tangential_restitution(double vn, double vt) {
  const double m = kRho * 4.0 / 3.0 * M_PI * kR * kR * kR, inertia = 0.4 * m * kR * kR;
  const double e_star = kE / (2.0 * (1.0 - kNu * kNu));
  const double g = kE / (2.0 * (1.0 + kNu)), g_star = g / (2.0 * (2.0 - kNu));
  const double kt_factor = 2.0 * 8.0 * g_star;
  // y = {xi, xi_dot, u_t (sphere tangential velocity), omega, s (spring)}
  auto rhs = [&](const std::array<double, 5>& y) {
    const double xi = std::max(y[0], 0.0), l = kR - 0.5 * xi;
    const double fn = 4.0 / 3.0 * e_star * std::sqrt(kR) * std::pow(xi, 1.5);
    const double kt = kt_factor * std::sqrt(kR * xi);
    const double ft = -2.0 / 3.0 * kt * y[4];
    const double contact_v = y[2] + y[3] * l;  // omega about -y: contact point moves at u + w l
    return std::array<double, 5>{y[1], -fn / m, ft / m, ft * l / inertia, contact_v};
  };
  std::array<double, 5> y{0.0, vn, vt, 0.0, 0.0};
  const double h = 1e-9;
  for (long k = 0; k < 10000000; ++k) {
    auto add = [](std::array<double, 5> a, const std::array<double, 5>& b, double c) {
      for (int i = 0; i < 5; ++i) a[i] += c * b[i];
      return a;
    };
    const auto k1 = rhs(y), k2 = rhs(add(y, k1, h / 2)), k3 = rhs(add(y, k2, h / 2)),
               k4 = rhs(add(y, k3, h));
    for (int i = 0; i < 5; ++i) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    if (k > 10 && y[0] <= 0.0) break;
  }
  return (y[2] + y[3] * kR) / vt;
}

TEST(ObliqueImpact, StickingRegime_SpringReturnsTangentialMotionElastically) {
  const double vn = 0.1, vt = 0.01;
  const Impact r =
      impact(vn, vt,
             {"materials.grain.friction=10.0", "materials.grain.tangential_damping=0.0",
              "materials.grain.dissipation_A=0.0"});
  ASSERT_TRUE(r.never_slipped);
  EXPECT_NEAR(r.v_after.z / vn, 1.0, 1e-3);  // elastic normal
  // Tangential restitution of the contact point velocity (omega_y > 0 moves it along -x).
  const double beta = (r.v_after.x - r.w_after.y * kR) / vt;
  const double beta_ref = sticking_reference_tangential_restitution(vn, vt);
  // Rigid-body Coulomb friction would stop the contact point at this small v_t / v_n (beta = 0);
  // the elastic spring instead returns most of its tangential speed, as the reduced model says.
  EXPECT_GT(beta_ref, 0.5);
  EXPECT_NEAR(beta, beta_ref, 0.01 * std::abs(beta_ref)) << beta << " vs " << beta_ref;
}

namespace {

// Acceleration along the slope from a least-squares parabola through s(t) after the transient.
double incline_acceleration(double theta_deg, double mu, bool& rolled) {
  const double th = theta_deg * M_PI / 180.0;
  const Vec3 n{std::sin(th), 0.0, std::cos(th)};
  const double m = kRho * 4.0 / 3.0 * M_PI * kR * kR * kR;
  const double e_star = kE / (2.0 * (1.0 - kNu * kNu));
  const double xi =
      std::pow(m * 9.81 * std::cos(th) / (4.0 / 3.0 * e_star * std::sqrt(kR)), 2.0 / 3.0);
  const Vec3 x0 = n * (kR - xi);
  Scene s = test_support::load_validation("sphere_on_incline.toml",
                                          {"walls.plane.0.normal=" + vec(n.x, n.y, n.z),
                                           "particles.0.position=" + vec(x0.x, x0.y, x0.z),
                                           fmt::format("materials.grain.friction={}", mu)});
  Simulation& sim = test_support::start(s);
  const ParticleArrays& p = sim.state().particles;
  const Vec3 down{std::cos(th), 0.0, -std::sin(th)};
  // Normal equations for s = c0 + c1 t + c2 t^2 over t in [0.05, 0.2] s.
  double S[5] = {0, 0, 0, 0, 0}, B[3] = {0, 0, 0};
  const long steps = static_cast<long>(std::ceil(s.run.duration / sim.state().dt));
  double max_slip = 0.0;
  for (long k = 1; k <= steps; ++k) {
    sim.step();
    const double t = sim.state().time;
    if (t < 0.05) continue;
    const double sd = dot(p.position[0] - x0, down);
    double tp = 1.0;
    for (int q = 0; q < 5; ++q, tp *= t) S[q] += tp;
    B[0] += sd, B[1] += sd * t, B[2] += sd * t * t;
    // Slip velocity of the contact point along the slope.
    const Vec3 vc = p.velocity[0] - cross(p.angular_velocity[0], n * kR);
    max_slip = std::max(max_slip, std::abs(dot(vc, down)));
  }
  rolled = max_slip < 1e-3 * dot(p.velocity[0], down);
  // Solve the 3x3 system by Cramer's rule.
  const double M[3][3] = {{S[0], S[1], S[2]}, {S[1], S[2], S[3]}, {S[2], S[3], S[4]}};
  auto det = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
           a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  double M2[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M2[i][j] = j == 2 ? B[i] : M[i][j];
  return 2.0 * det(M2) / det(M);
}

}  // namespace

TEST(Incline, BelowFrictionAngle_RollsWithoutSlipping_AtFiveSevenths) {
  const double theta = 20.0, mu = 0.3;
  ASSERT_LT(std::tan(theta * M_PI / 180.0), 3.5 * mu);
  bool rolled = false;
  const double a = incline_acceleration(theta, mu, rolled);
  const double expected = 5.0 / 7.0 * 9.81 * std::sin(theta * M_PI / 180.0);
  EXPECT_TRUE(rolled);
  EXPECT_NEAR(a, expected, 0.01 * expected);
}

TEST(Incline, AboveFrictionAngle_SlidesWithCoulombDeceleration) {
  const double theta = 60.0, mu = 0.3;
  ASSERT_GT(std::tan(theta * M_PI / 180.0), 3.5 * mu);
  bool rolled = true;
  const double a = incline_acceleration(theta, mu, rolled);
  const double th = theta * M_PI / 180.0;
  const double expected = 9.81 * (std::sin(th) - mu * std::cos(th));
  EXPECT_FALSE(rolled);
  EXPECT_NEAR(a, expected, 0.01 * expected);
}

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
