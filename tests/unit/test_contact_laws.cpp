#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <type_traits>

#include "sim/contact/contact_laws.hpp"
#include "sim/contact/fused.hpp"
#include "sim/contact/hertz_brilliantov_normal.hpp"
#include "sim/contact/materials.hpp"
#include "sim/contact/tangential_laws.hpp"
#include "sim/scene/scene.hpp"
#include "tests/common.hpp"
#include "tests/unit/material_fixtures.hpp"

using namespace granbeam;
using granbeam::test_support::grain;

TEST(HertzBrilliantov, Force_IsHertzPlusDampingAndNeverAttractive) {
  const MaterialTable t({grain()}, 2.0);
  const ContactParameters& p = t.pair(0, 0);
  const double sr = std::sqrt(1.25e-3), xi = 2e-5;
  const double elastic = p.hertz_factor * sr * std::pow(xi, 1.5);
  EXPECT_NEAR(HertzBrilliantovNormal::force(p, sr, xi, std::sqrt(xi), 0.0), elastic,
              1e-12 * elastic);
  const double approaching = HertzBrilliantovNormal::force(p, sr, xi, std::sqrt(xi), 0.5);
  EXPECT_NEAR(approaching, elastic + p.hertz_factor * sr * 1.5 * 7e-6 * std::sqrt(xi) * 0.5,
              1e-12 * approaching);
  // Fast separation: damping would pull; the force is clamped at zero.
  EXPECT_EQ(HertzBrilliantovNormal::force(p, sr, xi, std::sqrt(xi), -100.0), 0.0);
}

TEST(KruggelEmden, CoulombCap_LimitsForceAndResetsSpringToElasticPart) {
  const MaterialTable t({grain()}, 2.0);
  const ContactParameters& p = t.pair(0, 0);
  const double sr = std::sqrt(1.25e-3), xi = 1e-5, sx = std::sqrt(xi);
  const Vec3 n{0, 0, 1}, vt{1.0, 0, 0};
  Vec3 spring{};
  const double fn = 0.01;
  const Vec3 ft = KruggelEmdenTangential::force(p, sr, sx, 1e-4, fn, n, vt, 1e-6, spring);
  EXPECT_NEAR(norm(ft), 0.3 * fn, 1e-15);
  EXPECT_LT(ft.x, 0.0);  // opposes the sliding
  const double kt = p.tangential_factor * sr * sx;
  EXPECT_NEAR(spring.x, -ft.x / (2.0 / 3.0 * kt), 1e-18);
}

TEST(KruggelEmden, SpringRotation_KeepsLengthAndLiesInTheNewTangentPlane) {
  const MaterialTable t({grain()}, 2.0);
  ContactParameters p = t.pair(0, 0);
  p.friction = 1e9;  // no slip
  Vec3 spring{1e-6, 0, 0};
  const Vec3 n = normalized(Vec3{0.1, 0, 1});
  KruggelEmdenTangential::force(p, 0.03, 0.003, 1e-4, 1.0, n, {}, 1e-6, spring);
  EXPECT_NEAR(norm(spring), 1e-6, 1e-18);
  EXPECT_NEAR(dot(spring, n), 0.0, 1e-20);
}

// Below kSeriesBound the length-restoring factor (1 - u)^(-1/2) is the series 1 + u/2 + 3u^2/8:
// its truncation error (5u^3/16 < 3.2e-19) lies far below an ulp of 1, so it must agree with
// (1 - u)^(-1/2) in extended precision to rounding (one ulp) over the whole range, up to the
// bound itself; and the rotated spring keeps its length to rounding and lies in the new plane.
TEST(KruggelEmden, SpringRotationSeries_IsExactToRoundingUpToItsBound) {
  const MaterialTable t({grain()}, 2.0);
  ContactParameters p = t.pair(0, 0);
  p.friction = 1e9;  // no slip
  const double ulp = std::numeric_limits<double>::epsilon();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), expo(-14.0, 0.0);
  int series = 0;
  for (int k = 0; k < 2000; ++k) {
    // A spring in the old tangent plane (normal z) and a new normal tilted by sqrt(u) radians.
    const double u_target = KruggelEmdenTangential::kSeriesBound * std::pow(10.0, expo(rng));
    const double phi = std::atan2(unit(rng), unit(rng));
    const double tilt = std::sqrt(u_target);
    const Vec3 n = normalized(
        Vec3{std::sin(tilt) * std::cos(phi), std::sin(tilt) * std::sin(phi), std::cos(tilt)});
    const double len = 1e-6 * (1.5 + unit(rng));
    Vec3 spring{len * std::cos(phi + unit(rng)), len * std::sin(phi + unit(rng)), 0.0};
    const double s2 = fused_norm2(spring), ns = fused_dot(n, spring);
    const Vec3 projected{spring.x - n.x * ns, spring.y - n.y * ns, spring.z - n.z * ns};
    const double u = ns * ns / s2;
    if (!(u < KruggelEmdenTangential::kSeriesBound)) continue;
    ++series;
    const long double ref = 1.0L / std::sqrt(1.0L - static_cast<long double>(u));
    EXPECT_LE(std::abs(static_cast<long double>(
                           KruggelEmdenTangential::rotation_scale(s2, ns, projected)) -
                       ref),
              ulp)
        << "u = " << u;
    const double s_before = norm(spring);
    KruggelEmdenTangential::force(p, 0.03, 0.003, 1e-4, 1.0, n, {}, 1e-6, spring);
    EXPECT_NEAR(norm(spring), s_before, 4 * ulp * s_before) << "u = " << u;
    EXPECT_NEAR(dot(spring, n), 0.0, 4 * ulp * s_before) << "u = " << u;
  }
  EXPECT_GT(series, 1000);  // most draws lie below the bound (the others take the square root)
}

// The registry of laws by name (sim/contact/contact_laws.hpp).
TEST(ContactLaws, Registry_FindsEachLawByItsNameAndNoOther) {
  std::string found;
  EXPECT_TRUE(with_law<TangentialLaws>("kruggel_emden", [&]<class T>(std::type_identity<T>) {
    found = T::kName;
    EXPECT_TRUE(T::kHasHistory);
  }));
  EXPECT_EQ(found, "kruggel_emden");
  EXPECT_TRUE(with_law<TangentialLaws>(
      "none", [&]<class T>(std::type_identity<T>) { EXPECT_FALSE(T::kHasHistory); }));
  EXPECT_TRUE(has_law<NormalLaws>("hertz_brilliantov"));
  int calls = 0;
  EXPECT_FALSE(with_law<TangentialLaws>("Kruggel_Emden", [&](auto) { ++calls; }));
  EXPECT_FALSE(with_law<TangentialLaws>("", [&](auto) { ++calls; }));
  EXPECT_FALSE(has_law<NormalLaws>("none"));  // a tangential name is not a normal law
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(law_names<TangentialLaws>(), "kruggel_emden, none");
  EXPECT_EQ(law_names<NormalLaws>(), "hertz_brilliantov");
}

TEST(ContactLaws, UnknownLawInAScene_IsRefusedListingTheRegisteredOnes) {
  const std::string scene =
      test_support::one_grain_scene() + "[effects.contacts]\ntangential = \"linear_spring\"\n";
  try {
    load_scene_text(scene, "laws.toml");
    FAIL() << "an unknown tangential law was accepted";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("effects.contacts.tangential"), std::string::npos) << what;
    EXPECT_NE(what.find("'linear_spring'"), std::string::npos) << what;
    EXPECT_NE(what.find("(available: " + law_names<TangentialLaws>() + ")"), std::string::npos)
        << what;
  }
}
