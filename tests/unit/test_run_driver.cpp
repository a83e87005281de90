// The run driver's pure helpers (sim/io/run_driver.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "sim/io/run_driver.hpp"

using granbeam::progress_eta;

TEST(RunDriver, ProgressEta_OfASteadyPace_IsTheTimeTheRestTakesAtThatPace) {
  // From 0.2 to 0.5 in 300 s: 0.001 per second, so the remaining 0.5 takes 500 s.
  EXPECT_NEAR(progress_eta(0.2, 0.5, 300.0), 500.0, 1e-9);
  EXPECT_EQ(progress_eta(0.0, 1.0, 10.0), 0.0);  // done
}

TEST(RunDriver, ProgressEta_WithoutProgressOrTime_IsNaN) {
  EXPECT_TRUE(std::isnan(progress_eta(0.3, 0.3, 100.0)));          // no progress yet
  EXPECT_TRUE(std::isnan(progress_eta(0.3, 0.2, 100.0)));          // going back (cyclic)
  EXPECT_TRUE(std::isnan(progress_eta(0.1, 0.2, 0.0)));            // no time yet
  EXPECT_TRUE(std::isnan(progress_eta(std::nan(""), 0.2, 10.0)));  // never known
  EXPECT_TRUE(std::isnan(progress_eta(0.1, 1.5, 10.0)));           // not a fraction
}
