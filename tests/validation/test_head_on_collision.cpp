// Head-on collision of two spheres (docs/physics.md, "Validation formulas").
#include <gtest/gtest.h>

#include <cmath>

#include "tests/common.hpp"

using namespace granbeam;
using test_support::vec;

namespace {

constexpr double kR = 2.5e-3, kE = 1.0e8, kNu = 0.245, kRho = 2000.0, kA = 7.0e-6;

double mass() {
  return kRho * 4.0 / 3.0 * M_PI * kR * kR * kR;
}
double m_eff() {
  return 0.5 * mass();
}
double r_eff() {
  return 0.5 * kR;
}
double e_star() {
  return kE / (2.0 * (1.0 - kNu * kNu));
}
double rho_h() {
  return 4.0 / 3.0 * e_star() * std::sqrt(r_eff());
}

// Mueller & Poeschel (2011) Pade form of the restitution coefficient.
double pade_restitution(double v) {
  const double beta = 1.5 * kA * std::pow(rho_h() / m_eff(), 0.4);
  const double x = std::sqrt(beta) * std::pow(v, 0.1);
  return (1.0 + 0.501086 * x) /
         (1.0 + 0.501086 * x + 1.15345 * x * x + 0.577977 * x * x * x + 0.532178 * x * x * x * x);
}

struct Collision {
  double restitution = 0.0;
  double duration = 0.0;  // s, from linearly interpolated overlap zero crossings
};

// Runs one collision at relative impact speed v; dt_factor scales the automatic step.
Collision collide(double v, double A, double dt_factor = 0.02) {
  const double gap = 1.0e-6;
  Scene s = test_support::load_validation(
      "head_on_collision.toml",
      {"particles.0.position=" + vec(-kR - 0.5 * gap, 0, 0),
       "particles.1.position=" + vec(kR + 0.5 * gap, 0, 0),
       "particles.0.velocity=" + vec(0.5 * v, 0, 0), "particles.1.velocity=" + vec(-0.5 * v, 0, 0),
       fmt::format("materials.grain.dissipation_A={}", A), "materials.grain.friction=0.0",
       fmt::format("run.dt_factor={}", dt_factor)});
  Simulation& sim = test_support::start(s);
  const auto& p = sim.state().particles;
  auto overlap = [&] { return 2.0 * kR - norm(p.position[1] - p.position[0]); };
  double prev = overlap(), t_in = -1.0, t_out = -1.0;
  const double dt = sim.state().dt;
  for (long k = 0; k < 10000000 && t_out < 0.0; ++k) {
    sim.step();
    const double o = overlap();
    const double t = sim.state().time;
    if (prev <= 0.0 && o > 0.0 && t_in < 0.0) t_in = t - dt * o / (o - prev);
    if (prev > 0.0 && o <= 0.0 && t_in >= 0.0) t_out = t - dt * o / (o - prev);
    prev = o;
  }
  EXPECT_GT(t_out, 0.0) << "spheres did not separate";
  Collision c;
  c.duration = t_out - t_in;
  c.restitution = (p.velocity[1].x - p.velocity[0].x) / v;
  return c;
}

}  // namespace

TEST(HeadOnCollision, Restitution_MatchesMuellerPoeschel_AcrossSpeeds) {
  // Reference values from direct ODE integration (docs/physics.md); the Pade form agrees to 5e-4.
  const double speeds[] = {0.01, 0.1, 0.5, 1.0, 2.0, 5.0};
  const double reference[] = {0.922, 0.880, 0.839, 0.819, 0.796, 0.762};
  for (int k = 0; k < 6; ++k) {
    const double e = collide(speeds[k], kA).restitution;
    EXPECT_NEAR(e, pade_restitution(speeds[k]), 0.005 * pade_restitution(speeds[k]))
        << "v = " << speeds[k];
    EXPECT_NEAR(e, reference[k], 0.005 * reference[k]) << "v = " << speeds[k];
  }
}

TEST(HeadOnCollision, ElasticContactDuration_MatchesHertz) {
  const double v = 2.0;
  const double t_c = 2.868 * std::pow(m_eff() * m_eff() / (r_eff() * e_star() * e_star() * v), 0.2);
  EXPECT_NEAR(t_c, 1.64e-4, 0.005e-4);  // the value quoted in docs/physics.md
  const Collision c = collide(v, 0.0);
  EXPECT_NEAR(c.duration, t_c, 0.01 * t_c);
  EXPECT_NEAR(c.restitution, 1.0, 1e-3);  // elastic
}

TEST(HeadOnCollision, DurationError_ShrinksAtSecondOrderWithDt) {
  // Velocity Verlet is second order: halving dt quarters the error of the contact duration
  // (measured against a run at 1/16 of the coarsest step).
  const double v = 1.0;
  const double coarse = 0.08;
  const double ref = collide(v, 0.0, coarse / 16).duration;
  const double e1 = std::abs(collide(v, 0.0, coarse).duration - ref);
  const double e2 = std::abs(collide(v, 0.0, coarse / 2).duration - ref);
  const double e3 = std::abs(collide(v, 0.0, coarse / 4).duration - ref);
  const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
  EXPECT_NEAR(order12, 2.0, 0.3) << e1 << " " << e2 << " " << e3;
  EXPECT_NEAR(order23, 2.0, 0.3) << e1 << " " << e2 << " " << e3;
}

TEST(HeadOnCollision, RestitutionError_ShrinksAtLeastFirstOrderWithDt) {
  // Damping sees the half-step velocity, so velocity Verlet is first order for dissipative
  // forces; the sqrt(xi) onset of the damping term adds a small step-phase scatter. Assert that
  // the error falls monotonically and at least linearly over a factor 4 in dt.
  const double v = 1.0;
  const double ref = collide(v, kA, 0.02 / 64).restitution;
  const double e1 = std::abs(collide(v, kA, 0.02).restitution - ref);
  const double e2 = std::abs(collide(v, kA, 0.01).restitution - ref);
  const double e3 = std::abs(collide(v, kA, 0.005).restitution - ref);
  EXPECT_GT(e1, e2);
  EXPECT_GT(e2, e3);
  EXPECT_GE(0.5 * std::log2(e1 / e3), 1.0) << e1 << " " << e2 << " " << e3;
}
