// Frictional contact with planes: oblique impacts and a sphere on an incline.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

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
