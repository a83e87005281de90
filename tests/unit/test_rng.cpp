#include <gtest/gtest.h>

#include "sim/core/rng.hpp"

using namespace granbeam;

TEST(Rng, SameSeed_SameStream_AndUniformMeanIsHalf) {
  Rng a(42), b(42), c(43);
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const double x = a.uniform();
    EXPECT_EQ(x, b.uniform());
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
    sum += x;
  }
  EXPECT_NE(a.next(), c.next());
  // Mean of 1e5 uniforms: standard error 0.29/sqrt(1e5) = 9e-4; 5 sigma.
  EXPECT_NEAR(sum / 100000, 0.5, 4.6e-3);
}
