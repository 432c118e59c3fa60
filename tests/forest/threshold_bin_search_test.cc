#include "handpose/forest/threshold_bin_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "handpose/core/error.h"
#include "handpose/forest/depth_feature.h"

namespace handpose {
namespace {

std::size_t UpperBoundIndex(const std::vector<float>& thresholds, float response) {
  return static_cast<std::size_t>(std::upper_bound(thresholds.begin(), thresholds.end(), response) - thresholds.begin());
}

// Every threshold, its float neighbours on both sides, both zeros, and a spread of random responses.
void ExpectSameAsUpperBound(const std::vector<float>& thresholds) {
  const ThresholdBinSearch search(thresholds);
  std::vector<float> responses = {0.0f, -0.0f, std::numeric_limits<float>::denorm_min(), -std::numeric_limits<float>::denorm_min(),
                                  std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest()};
  for (float t : thresholds) {
    responses.push_back(t);
    responses.push_back(std::nextafter(t, -INFINITY));
    responses.push_back(std::nextafter(t, INFINITY));
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uniform(-20000.0f, 20000.0f);
  for (int i = 0; i < 100000; ++i) responses.push_back(uniform(rng));
  for (float r : responses) ASSERT_EQ(search.Bin(r), UpperBoundIndex(thresholds, r)) << "response " << r;
}

TEST(ThresholdBinSearch, MatchesUpperBoundOnTheForestsThresholds) { ExpectSameAsUpperBound(FeatureThresholds(FeatureSamplingOptions{})); }

TEST(ThresholdBinSearch, MatchesUpperBoundOnDenseAndUnevenThresholds) {
  // Many thresholds in one bucket at any table size, repeated values, and a single threshold.
  ExpectSameAsUpperBound({1.0f, 1.0000001f, 1.0000002f, 1.0000002f, 1.5f, 2.0f});
  ExpectSameAsUpperBound({-3.0f});
  ExpectSameAsUpperBound(std::vector<float>{});
  FeatureSamplingOptions fine;
  fine.threshold_levels = 400;
  ExpectSameAsUpperBound(FeatureThresholds(fine));
}

TEST(ThresholdBinSearch, RejectsUnsortedOrInfiniteThresholds) {
  EXPECT_THROW(ThresholdBinSearch(std::vector<float>{2.0f, 1.0f}), Error);
  EXPECT_THROW(ThresholdBinSearch(std::vector<float>{1.0f, std::numeric_limits<float>::infinity()}), Error);
}

}  // namespace
}  // namespace handpose
