#include "handpose/convnet/fit_heatmap_peak.h"

#include <gtest/gtest.h>

#include <cmath>

#include "handpose/core/error.h"
#include "handpose/core/random.h"

namespace handpose {
namespace {

constexpr int kSize = 18;

// Adds a * Gaussian(centre, sigma) to an 18 x 18 map.
void AddGaussian(std::vector<float>& map, const Eigen::Vector2d& centre, double sigma, double amplitude) {
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const double d2 = (Eigen::Vector2d(x, y) - centre).squaredNorm();
      map[static_cast<std::size_t>(y * kSize + x)] += static_cast<float>(amplitude * std::exp(-d2 / (2 * sigma * sigma)));
    }
  }
}

// The lobe's weighted centroid, the estimate the fit must beat where the border cuts the Gaussian.
Eigen::Vector2d Centroid(const std::vector<float>& map, double threshold) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double mass = 0;
  const float maximum = *std::max_element(map.begin(), map.end());
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const double v = map[static_cast<std::size_t>(y * kSize + x)];
      if (v < threshold * maximum) continue;
      sum += v * Eigen::Vector2d(x, y);
      mass += v;
    }
  }
  return sum / mass;
}

TEST(FitHeatmapPeak, RecoversASubPixelCentreUnderNoise) {
  Rng rng(5);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const double x = rng.Uniform(3, 14), y = rng.Uniform(3, 14);  // one draw after the other
    const Eigen::Vector2d centre(x, y);
    std::vector<float> map(kSize * kSize, 0.0f);
    AddGaussian(map, centre, rng.Uniform(0.8, 1.5), 1.0);
    for (float& v : map) v += static_cast<float>(rng.Normal(0, 0.02));
    const HeatmapPeak peak = FitHeatmapPeak(map, kSize);
    ASSERT_TRUE(peak.valid);
    EXPECT_TRUE(peak.fit_converged);
    EXPECT_EQ(peak.lobes, 1);
    EXPECT_GT(peak.confidence, 0.9);
    worst = std::max(worst, (peak.uv - centre).norm());
  }
  EXPECT_LT(worst, 0.08) << "sub-pixel accuracy at 2 % noise";
}

TEST(FitHeatmapPeak, IsNotPulledInwardByTheBorder) {
  // A Gaussian centred half a pixel from the edge: half of it is off the map.
  const Eigen::Vector2d centre(0.4, 9.3);
  std::vector<float> map(kSize * kSize, 0.0f);
  AddGaussian(map, centre, 1.2, 0.8);
  const HeatmapPeak peak = FitHeatmapPeak(map, kSize);
  ASSERT_TRUE(peak.fit_converged);
  EXPECT_LT((peak.uv - centre).norm(), 0.05);
  EXPECT_NEAR(peak.sigma.x(), 1.2, 0.05);
  const Eigen::Vector2d centroid = Centroid(map, HeatmapPeakOptions().relative_threshold);
  EXPECT_GT(centroid.x() - centre.x(), 0.3) << "the centroid is biased; the fit must not be";
}

TEST(FitHeatmapPeak, KeepsTheLobeOfTheMaximum) {
  std::vector<float> map(kSize * kSize, 0.0f);
  AddGaussian(map, {4.2, 5.6}, 1.0, 1.0);
  AddGaussian(map, {13.7, 12.1}, 1.0, 0.6);
  const HeatmapPeak peak = FitHeatmapPeak(map, kSize);
  EXPECT_EQ(peak.lobes, 2);
  EXPECT_LT((peak.uv - Eigen::Vector2d(4.2, 5.6)).norm(), 0.05);
  // Its share of the thresholded mass.
  double lobe = 0, total = 0;
  const double threshold = 0.2 * *std::max_element(map.begin(), map.end());
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const double v = map[static_cast<std::size_t>(y * kSize + x)];
      if (v < threshold) continue;
      total += v;
      if (x < 9) lobe += v;
    }
  }
  EXPECT_NEAR(peak.confidence, lobe / total, 1e-6);
  EXPECT_GT(peak.confidence, 0.6);
}

TEST(FitHeatmapPeaks, AWeakerMapYieldsALobeAStrongerMapClaims) {
  // Map 0 hesitates between P (stronger) and Q; map 1 is sure of P. Map 0 must take Q.
  const Eigen::Vector2d p(5.3, 6.2), q(12.6, 11.4), r(9.1, 3.3);
  std::vector<float> maps(3 * kSize * kSize, 0.0f);
  std::vector<float> map0(kSize * kSize, 0.0f), map1(kSize * kSize, 0.0f), map2(kSize * kSize, 0.0f);
  AddGaussian(map0, p, 1.0, 1.0);
  AddGaussian(map0, q, 1.0, 0.7);
  AddGaussian(map1, p, 1.0, 1.0);
  AddGaussian(map2, r, 1.0, 1.0);
  std::copy(map0.begin(), map0.end(), maps.begin());
  std::copy(map1.begin(), map1.end(), maps.begin() + kSize * kSize);
  std::copy(map2.begin(), map2.end(), maps.begin() + 2 * kSize * kSize);
  const std::vector<HeatmapPeak> peaks = FitHeatmapPeaks(maps, 3, kSize);
  ASSERT_EQ(peaks.size(), 3u);
  EXPECT_LT((peaks[0].uv - q).norm(), 0.05) << peaks[0].uv.transpose();
  EXPECT_LT((peaks[1].uv - p).norm(), 0.05);
  EXPECT_LT((peaks[2].uv - r).norm(), 0.05);
  // Alone, map 0 keeps its maximal lobe.
  EXPECT_LT((FitHeatmapPeak(map0, kSize).uv - p).norm(), 0.05);
  // Without an alternative worth taking, it keeps the shared lobe.
  HeatmapPeakOptions strict;
  strict.min_alternative_confidence = 0.9;
  EXPECT_LT((FitHeatmapPeaks(maps, 3, kSize, strict)[0].uv - p).norm(), 0.05);
}

TEST(FitHeatmapPeak, EmptyMapsAndBadInput) {
  std::vector<float> flat(kSize * kSize, -0.1f);
  const HeatmapPeak peak = FitHeatmapPeak(flat, kSize);
  EXPECT_FALSE(peak.valid);
  EXPECT_EQ(peak.confidence, 0);
  EXPECT_THROW(FitHeatmapPeak(flat, kSize + 1), Error);
  HeatmapPeakOptions bad;
  bad.relative_threshold = 1.5;
  EXPECT_THROW(FitHeatmapPeak(flat, kSize, bad), Error);
}

}  // namespace
}  // namespace handpose
