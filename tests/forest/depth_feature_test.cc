#include "handpose/forest/depth_feature.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "handpose/core/error.h"
#include "handpose/forest/train_forest.h"

namespace handpose {
namespace {

TEST(DepthFeature, OffsetsScaleWithDepthAndBordersReadAsBackground) {
  cv::Mat depth(20, 20, CV_16UC1, cv::Scalar(1000));
  depth.at<std::uint16_t>(10, 14) = 900;
  depth.at<std::uint16_t>(10, 17) = 0;  // missing reading
  DepthFeature feature{FeatureKind::kDepthDifference, 4000, 0, 0, 0, 0};
  // At 1000 mm an offset of 4000 px*mm is 4 pixels.
  EXPECT_FLOAT_EQ(FeatureResponse(feature, depth, 10, 10, 1000), -100);
  // At 500 mm the same offset is 8 pixels: from (10, 10) to (18, 10).
  EXPECT_FLOAT_EQ(FeatureResponse(feature, depth, 10, 10, 500), 500);
  // Off the image and at missing depth: the background constant.
  EXPECT_FLOAT_EQ(FeatureResponse(feature, depth, 18, 10, 1000), kBackgroundDepthMm - 1000);
  DepthFeature to_hole{FeatureKind::kDepthDifference, 7000, 0, 0, 0, 0};
  EXPECT_FLOAT_EQ(FeatureResponse(to_hole, depth, 10, 10, 1000), kBackgroundDepthMm - 1000);
  DepthFeature two{FeatureKind::kTwoOffsets, 4000, 0, -4000, 0, 0};
  EXPECT_FLOAT_EQ(FeatureResponse(two, depth, 10, 10, 1000), -100);
  EXPECT_FLOAT_EQ(DepthOrBackground(depth, -1, 0), kBackgroundDepthMm);
}

TEST(DepthFeature, SamplesComeFromLogSpacedSetsOfBothSigns) {
  FeatureSamplingOptions options;
  Rng rng(3);
  int negative = 0, zero_threshold = 0, two_offsets = 0;
  for (int i = 0; i < 2000; ++i) {
    const DepthFeature f = SampleDepthFeature(options, rng);
    ASSERT_GE(std::abs(f.du1), options.min_offset * 0.999f);
    ASSERT_LE(std::abs(f.du1), options.max_offset * 1.001f);
    negative += f.du1 < 0;
    zero_threshold += f.threshold == 0;
    two_offsets += f.kind == FeatureKind::kTwoOffsets;
  }
  EXPECT_NEAR(negative, 1000, 120);
  EXPECT_GT(zero_threshold, 10);
  EXPECT_NEAR(two_offsets, 1000, 120);
  options.min_offset = -1;
  EXPECT_THROW(options.Check(), Error);
}

TEST(InformationGain, MatchesHandComputedEntropies) {
  // A perfect split of 10/10 gains one bit; a useless one gains nothing.
  EXPECT_NEAR(InformationGain({10, 0}, {0, 10}), 1.0, 1e-12);
  EXPECT_NEAR(InformationGain({5, 5}, {5, 5}), 0.0, 1e-12);
  // Parent 8 bg / 4 hand: H = 0.9183; left (6, 0) H = 0, right (2, 4) H = 0.9183: gain = 0.9183 - 0.5 * 0.9183.
  EXPECT_NEAR(InformationGain({6, 0}, {2, 4}), 0.9182958 * 0.5, 1e-6);
}

}  // namespace
}  // namespace handpose
