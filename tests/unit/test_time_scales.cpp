#include <gtest/gtest.h>

#include <cmath>

#include "sim/contact/time_scales.hpp"
#include "tests/unit/material_fixtures.hpp"

using namespace granbeam;
using granbeam::test_support::grain;

TEST(TimeScales, RayleighAndHertzTimes_MatchPhysicsMdValues) {
  // t_c = 1.64e-4 s for two R = 2.5 mm spheres at 2 m/s (docs/physics.md).
  const double m = 2000 * 4.0 / 3.0 * M_PI * std::pow(2.5e-3, 3);
  const double e_star = 1e8 / (2 * (1 - 0.245 * 0.245));
  EXPECT_NEAR(hertz_contact_time(m / 2, 1.25e-3, e_star, 2.0), 1.64e-4, 0.005e-4);
  const double g = 1e8 / (2 * 1.245);
  EXPECT_NEAR(rayleigh_time(2.5e-3, grain()),
              M_PI * 2.5e-3 * std::sqrt(2000 / g) / (0.1631 * 0.245 + 0.8766), 1e-15);
}
