// The contact-point evaluator (sim/contact/contact_point.hpp): what every contact loop gets from
// the laws through it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <tuple>
#include <type_traits>

#include "sim/contact/contact_laws.hpp"
#include "sim/contact/contact_point.hpp"
#include "sim/contact/materials.hpp"
#include "tests/unit/material_fixtures.hpp"

using namespace granbeam;
using granbeam::test_support::grain;

namespace {

using V = simd::Vd;
constexpr int kW = V::kWidth;

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// kW random contacts of a grain of radius ~1 mm at up to 1 m/s and 100 rad/s, overlaps from
// 1e-9 to 1e-5 m, springs of 0 (a new contact) to 1e-5 m (many slip).
struct RandomContacts {
  ContactPoint c[kW];
  Vec3 spring[kW];
  explicit RandomContacts(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0), e(-9.0, -5.0);
    for (int l = 0; l < kW; ++l) {
      ContactPoint& p = c[l];
      p.n = normalized(Vec3{u(rng), u(rng), u(rng)});
      p.xi = std::pow(10.0, e(rng));
      p.sqrt_xi = std::sqrt(p.xi);
      p.sqrt_reff = std::sqrt(1e-3 * (1.0 + 0.2 * u(rng)));
      p.v_rel = Vec3{u(rng), u(rng), u(rng)};
      p.spin = Vec3{u(rng), u(rng), u(rng)} * 0.1;
      p.m_eff = 1e-5 * (1.5 + u(rng));
      spring[l] = l % 3 == 0 ? Vec3{} : Vec3{u(rng), u(rng), u(rng)} * 1e-5;
    }
  }
};

template <class Normal, class Tangential, class Arith>
void expect_lanes_have_scalar_bits(const ContactParameters& cp, std::mt19937_64& rng) {
  constexpr double dt = 1e-6;
  for (int trial = 0; trial < 200; ++trial) {
    RandomContacts r(rng);
    double buf[13][kW];
    for (int l = 0; l < kW; ++l) {
      const ContactPoint& p = r.c[l];
      const double in[13] = {p.n.x,       p.n.y,     p.n.z,     p.xi,      p.sqrt_xi,
                             p.sqrt_reff, p.v_rel.x, p.v_rel.y, p.v_rel.z, p.spin.x,
                             p.spin.y,    p.spin.z,  p.m_eff};
      for (int q = 0; q < 13; ++q) buf[q][l] = in[q];
    }
    ContactLanes<V> c;
    c.n = {V::load(buf[0]), V::load(buf[1]), V::load(buf[2])};
    c.xi = V::load(buf[3]), c.sqrt_xi = V::load(buf[4]), c.sqrt_reff = V::load(buf[5]);
    c.v_rel = {V::load(buf[6]), V::load(buf[7]), V::load(buf[8])};
    c.spin = {V::load(buf[9]), V::load(buf[10]), V::load(buf[11])};
    c.m_eff = V::load(buf[12]);
    double sx[kW], sy[kW], sz[kW];
    for (int l = 0; l < kW; ++l)
      sx[l] = r.spring[l].x, sy[l] = r.spring[l].y, sz[l] = r.spring[l].z;
    Lanes3<V> s{V::load(sx), V::load(sy), V::load(sz)};
    const ContactForceLanes<V> lanes =
        contact_force_lanes<Normal, Tangential, Arith>(cp, c, V(dt), s);
    double out[10][kW];
    const V got[10] = {lanes.f_n,      lanes.f.x,      lanes.f.y, lanes.f.z, lanes.n_x_ft.x,
                       lanes.n_x_ft.y, lanes.n_x_ft.z, s.x,       s.y,       s.z};
    for (int q = 0; q < 10; ++q) got[q].store(out[q]);
    for (int l = 0; l < kW; ++l) {
      Vec3 spring = r.spring[l];
      const ContactForce one = contact_force<Normal, Tangential, Arith>(cp, r.c[l], dt, spring);
      const double want[10] = {one.f_n,      one.f.x,      one.f.y,  one.f.z,  one.n_x_ft.x,
                               one.n_x_ft.y, one.n_x_ft.z, spring.x, spring.y, spring.z};
      for (int q = 0; q < 10; ++q)
        ASSERT_TRUE(same_bits(out[q][l], want[q]))
            << "trial " << trial << " lane " << l << " output " << q << ": " << out[q][l] << " vs "
            << want[q];
    }
  }
}

template <class Arith>
void for_every_law_pair(const ContactParameters& cp, std::mt19937_64& rng) {
  auto over_tangential = [&]<class Normal, class... T>(std::type_identity<Normal>,
                                                       std::tuple<T...>*) {
    (expect_lanes_have_scalar_bits<Normal, T, Arith>(cp, rng), ...);
  };
  [&]<class... N>(std::tuple<N...>*) {
    (over_tangential(std::type_identity<N>{}, static_cast<TangentialLaws*>(nullptr)), ...);
  }(static_cast<NormalLaws*>(nullptr));
}

}  // namespace

TEST(ContactPoint, LanesHaveTheScalarBits_ForEveryRegisteredLawPairAndBothArithmetics) {
  Material m = grain();
  m.friction = 0.5;
  m.dissipation_A = 2e-6;
  const MaterialTable t({m}, 2.0);
  std::mt19937_64 rng(20261224);
  for_every_law_pair<FusedArithmetic>(t.pair(0, 0), rng);
  for_every_law_pair<PlainArithmetic>(t.pair(0, 0), rng);
}

// A grain sliding along x on a surface with normal z, fast enough to slip in one step: the
// tangential force is mu F_n against the slip, the total force n F_n + F_t, and n x F_t the
// torque arm's factor; both arithmetics agree to rounding (a few ulps of the force).
TEST(ContactPoint, SlidingContact_GivesCoulombForceAgainstTheSlipAndItsCrossProduct) {
  const MaterialTable t({grain()}, 2.0);
  const ContactParameters& cp = t.pair(0, 0);
  ContactPoint c;
  c.n = {0.0, 0.0, 1.0};
  c.xi = 1e-5, c.sqrt_xi = std::sqrt(1e-5), c.sqrt_reff = std::sqrt(1e-3);
  c.v_rel = {1.0, 0.0, -0.01};  // sliding along +x, approaching
  c.spin = {0.0, 0.0, 0.0};
  c.m_eff = 1e-5;
  Vec3 spring_f, spring_p;
  const ContactForce f =
      contact_force<HertzBrilliantovNormal, KruggelEmdenTangential, FusedArithmetic>(cp, c, 1e-6,
                                                                                     spring_f);
  const ContactForce p =
      contact_force<HertzBrilliantovNormal, KruggelEmdenTangential, PlainArithmetic>(cp, c, 1e-6,
                                                                                     spring_p);
  EXPECT_NEAR(f.f_n, HertzBrilliantovNormal::force(cp, c.sqrt_reff, c.xi, c.sqrt_xi, 0.01),
              1e-14 * f.f_n);
  EXPECT_NEAR(norm(f.f_t), cp.friction * f.f_n, 1e-12 * f.f_n);
  EXPECT_LT(f.f_t.x, 0.0);
  EXPECT_NEAR(f.f_t.y, 0.0, 1e-15 * f.f_n);
  EXPECT_NEAR(f.f.z, f.f_n, 1e-14 * f.f_n);
  EXPECT_NEAR(f.n_x_ft.y, f.f_t.x, 1e-14 * f.f_n);  // z x (F_t,x x) = F_t,x y
  for (const auto& [a, b] :
       {std::pair{f.f.x, p.f.x}, std::pair{f.f.z, p.f.z}, std::pair{f.n_x_ft.y, p.n_x_ft.y}})
    EXPECT_NEAR(a, b, 1e-14 * f.f_n);
  // Frictionless: the normal force alone, along n.
  Vec3 unused;
  const ContactForce n =
      contact_force<HertzBrilliantovNormal, NoTangential, PlainArithmetic>(cp, c, 1e-6, unused);
  EXPECT_EQ(n.f_n, f.f_n);
  EXPECT_EQ(n.f.x, 0.0);
  EXPECT_EQ(n.f.z, n.f_n);
}
