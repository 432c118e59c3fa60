#include "handpose/convnet/peak_spread_weight.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "handpose/core/error.h"

namespace handpose {
namespace {

constexpr int kSize = 18;

// A peak fitted to an 18 x 18 map holding one Gaussian of this deviation.
HeatmapPeak FittedPeak(double sigma) {
  std::vector<float> map(kSize * kSize, 0.0f);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      map[static_cast<std::size_t>(y * kSize + x)] =
          static_cast<float>(std::exp(-((x - 8.3) * (x - 8.3) + (y - 9.6) * (y - 9.6)) / (2 * sigma * sigma)));
  // The whole Gaussian, not only what is above the default 20 % of the maximum, so the fit sees its width.
  return FitHeatmapPeak(map, kSize, {.relative_threshold = 0.01});
}

TEST(PeakSpreadWeight, OffWeighsEveryPeakOne) {
  EXPECT_DOUBLE_EQ(PeakSpreadWeight(FittedPeak(3.0), {}), 1.0);
}

TEST(PeakSpreadWeight, SharpPeaksKeepTheirWeightAndWideOnesLoseItAsAPower) {
  const PeakSpreadWeightOptions options{.reference_sigma = 1.2, .exponent = 4};
  EXPECT_DOUBLE_EQ(PeakSpreadWeight(FittedPeak(1.0), options), 1.0);
  const HeatmapPeak wide = FittedPeak(2.4);
  ASSERT_TRUE(wide.valid);
  ASSERT_NEAR(wide.sigma.x(), 2.4, 0.05);
  EXPECT_NEAR(PeakSpreadWeight(wide, options), std::pow(1.2 / std::sqrt(wide.sigma.x() * wide.sigma.y()), 4), 1e-12);
  EXPECT_NEAR(PeakSpreadWeight(wide, options), 1.0 / 16, 0.01);
  // Wider still weighs less; a higher exponent falls faster.
  EXPECT_LT(PeakSpreadWeight(FittedPeak(3.0), options), PeakSpreadWeight(wide, options));
  EXPECT_LT(PeakSpreadWeight(wide, {.reference_sigma = 1.2, .exponent = 8}), PeakSpreadWeight(wide, options));
}

TEST(PeakSpreadWeight, InvalidOrDegeneratePeaksWeighOne) {
  const PeakSpreadWeightOptions options{.reference_sigma = 1.2, .exponent = 4};
  EXPECT_DOUBLE_EQ(PeakSpreadWeight(HeatmapPeak{}, options), 1.0);
  HeatmapPeak degenerate = FittedPeak(2.0);
  degenerate.sigma.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_DOUBLE_EQ(PeakSpreadWeight(degenerate, options), 1.0);
}

TEST(PeakSpreadWeight, CheckRejectsBadOptions) {
  EXPECT_THROW((PeakSpreadWeightOptions{.reference_sigma = -1}.Check()), Error);
  EXPECT_THROW((PeakSpreadWeightOptions{.reference_sigma = std::numeric_limits<double>::quiet_NaN()}.Check()), Error);
  EXPECT_THROW((PeakSpreadWeightOptions{.reference_sigma = 1, .exponent = 0}.Check()), Error);
  EXPECT_NO_THROW((PeakSpreadWeightOptions{.reference_sigma = 1.2, .exponent = 4}.Check()));
}

}  // namespace
}  // namespace handpose
