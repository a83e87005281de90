// The frame pair a strain increment apart nearest a stress (analysis/frame_selection.hpp) and the
// nearest-sample lookup it is built on (analysis/granbeam_file.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/frame_selection.hpp"

using namespace granbeam::analysis;

namespace {
// Frames every 0.1 s, sigma = 1000 Pa/s t sampled every 0.05 s (twice per frame).
std::vector<double> frame_times(int n) {
  std::vector<double> t;
  for (int k = 0; k < n; ++k) t.push_back(0.1 * k);
  return t;
}
Series ramp(double rate, int samples, double dt) {
  Series s;
  for (int k = 0; k < samples; ++k) s.time.push_back(dt * k), s.value.push_back(rate * dt * k);
  return s;
}
}  // namespace

TEST(AnalysisFrames, ValueAtTime_TakesTheNearestSample_TheFirstOfATie) {
  const Series s{{0.0, 1.0, 2.0}, {10.0, 20.0, 30.0}};
  EXPECT_EQ(value_at_time(s, 0.4), 10.0);
  EXPECT_EQ(value_at_time(s, 1.6), 30.0);
  EXPECT_EQ(value_at_time(s, 0.5), 10.0);  // equally near 0 and 1: the first
  EXPECT_EQ(value_at_time(s, -5.0), 10.0);
  EXPECT_TRUE(std::isnan(value_at_time(Series{}, 1.0)));
}

TEST(AnalysisFrames, NearestSigmaPair_OfALinearRamp_IsTheAnalyticPair) {
  // sigma(t) = 1000 t: the pair (k, k + 2) has mean sigma 1000 * 0.1 (k + 1) = 100 (k + 1) Pa, so
  // 430 Pa is nearest k = 3 (400 Pa) and 460 Pa nearest k = 4 (500 Pa).
  const auto t = frame_times(10);
  const Series sigma = ramp(1000.0, 21, 0.05);
  auto p = nearest_sigma_pair(t, sigma, {}, 2, 430.0);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->ref, 3u);
  EXPECT_EQ(p->cur, 5u);
  EXPECT_EQ(nearest_sigma_pair(t, sigma, {}, 2, 460.0)->ref, 4u);
  // Beyond the last pair (k = 7, 800 Pa): the last pair.
  EXPECT_EQ(nearest_sigma_pair(t, sigma, {}, 2, 1e6)->ref, 7u);
}

TEST(AnalysisFrames, NearestSigmaPair_StopsWhereTheLaterFrameUnloads) {
  // Unloading from t = 0.55 s: pairs whose later frame is at t >= 0.6 s are left out, so the
  // highest stress reachable is the pair (3, 5), 400 Pa.
  const auto t = frame_times(10);
  const Series sigma = ramp(1000.0, 21, 0.05);
  Series dir = sigma;
  for (std::size_t k = 0; k < dir.value.size(); ++k) dir.value[k] = dir.time[k] < 0.55 ? 1 : -1;
  EXPECT_EQ(nearest_sigma_pair(t, sigma, dir, 2, 800.0)->ref, 3u);
}

TEST(AnalysisFrames, NearestSigmaPair_IsEmptyWithFewerFramesThanTheStride) {
  EXPECT_FALSE(nearest_sigma_pair(frame_times(2), ramp(1000.0, 21, 0.05), {}, 2, 0.0));
  // A stress that was never sampled (an empty series) has no distance to any pair.
  EXPECT_FALSE(nearest_sigma_pair(frame_times(10), Series{}, {}, 2, 0.0));
}
