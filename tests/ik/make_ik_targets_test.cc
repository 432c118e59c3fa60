#include "handpose/ik/make_ik_targets.h"

#include <gtest/gtest.h>

#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

// A 640 x 480 image with no readings but a 20 x 20 patch at `hand_mm` around (300, 200), and one pixel
// of background at 2000 mm inside it.
cv::Mat HandPatch(std::uint16_t hand_mm) {
  cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(0));
  depth(cv::Rect(290, 190, 20, 20)).setTo(hand_mm);
  depth.at<std::uint16_t>(200, 300) = 2000;
  return depth;
}

TEST(LookUpDepth, MedianOfReadingsInTheBand) {
  const cv::Mat depth = HandPatch(700);
  const auto d = LookUpDepth(depth, NyuCameraIntrinsics(), {300.2, 199.8}, 710);
  ASSERT_TRUE(d.has_value());
  EXPECT_DOUBLE_EQ(*d, 700);  // the 2000 mm pixel is outside the band
  // Without a band the median is still robust to one outlier.
  EXPECT_DOUBLE_EQ(*LookUpDepth(depth, NyuCameraIntrinsics(), {300, 200}, 0), 700);
}

TEST(LookUpDepth, NoReadingsOrAllOutsideTheBandGiveNone) {
  const cv::Mat depth = HandPatch(700);
  EXPECT_FALSE(LookUpDepth(depth, NyuCameraIntrinsics(), {100, 100}, 700).has_value());   // no readings
  EXPECT_FALSE(LookUpDepth(depth, NyuCameraIntrinsics(), {300, 200}, 1200).has_value());  // outside the band
  EXPECT_FALSE(LookUpDepth(cv::Mat(), NyuCameraIntrinsics(), {300, 200}, 700).has_value());
  // At the patch's corner only 2 x 2 readings fall in the window: fewer than 5 asked for.
  DepthLookupOptions options;
  options.min_readings = 5;
  EXPECT_FALSE(LookUpDepth(depth, NyuCameraIntrinsics(), {289, 189}, 700, options).has_value());
  options.min_readings = 4;
  EXPECT_TRUE(LookUpDepth(depth, NyuCameraIntrinsics(), {289, 189}, 700, options).has_value());
}

TEST(LookUpDepth, OnTheMaskOnlyTheHandsReadingsCount) {
  // A finger at 700 mm in front of a palm at 780 mm, both in the band; the window straddles the edge.
  cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(780));
  depth(cv::Rect(300, 190, 3, 20)).setTo(700);
  cv::Mat mask(480, 640, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(300, 190, 3, 20)).setTo(255);
  const Eigen::Vector2d beside(299, 200);  // one pixel left of the finger: 2 of the 5 columns on it
  EXPECT_DOUBLE_EQ(*LookUpDepth(depth, NyuCameraIntrinsics(), beside, 740), 780) << "the palm's majority";
  EXPECT_DOUBLE_EQ(*LookUpDepth(depth, NyuCameraIntrinsics(), beside, 740, {}, mask), 700);
  // Off the mask altogether: too few readings.
  EXPECT_FALSE(LookUpDepth(depth, NyuCameraIntrinsics(), {320, 200}, 740, {}, mask).has_value());
  EXPECT_THROW(LookUpDepth(depth, NyuCameraIntrinsics(), beside, 740, {}, cv::Mat(10, 10, CV_8UC1)), Error);
  // MakeIkTargets passes it on.
  std::vector<IkTarget> targets;
  MakeIkTargets({1}, {{beside, 1.0}}, depth, NyuCameraIntrinsics(), 740, {}, targets, mask);
  ASSERT_TRUE(targets[0].has_depth);
  EXPECT_DOUBLE_EQ(targets[0].uvd.z(), 700 + DepthLookupOptions().surface_offset_mm);
}

TEST(LookUpDepth, EvenCountTakesTheMeanOfTheMiddleReadings) {
  cv::Mat depth(10, 10, CV_16UC1, cv::Scalar(0));
  depth.at<std::uint16_t>(5, 5) = 600;
  depth.at<std::uint16_t>(5, 6) = 610;
  DepthLookupOptions options;
  options.min_readings = 2;
  EXPECT_DOUBLE_EQ(*LookUpDepth(depth, NyuCameraIntrinsics(), {5, 5}, 0, options), 605);
}

TEST(MakeIkTargets, SwitchesBetweenThreeAndTwoDimensionalTargets) {
  const cv::Mat depth = HandPatch(700);
  const std::vector<int> keypoints = {3, 7, 9};
  const std::vector<KeypointObservation> observations = {
      {{301, 201}, 0.9},   // on the hand: 3D
      {{50, 60}, 0.5},     // no reading: 2D
      {{300, 200}, 0.7}};  // on the hand; its centre pixel (background) is ignored: 3D
  std::vector<IkTarget> targets;
  DepthLookupOptions options;
  options.surface_offset_mm = 0;
  MakeIkTargets(keypoints, observations, depth, NyuCameraIntrinsics(), 700, options, targets);
  ASSERT_EQ(targets.size(), 3u);
  EXPECT_TRUE(targets[0].has_depth);
  EXPECT_DOUBLE_EQ(targets[0].uvd.z(), 700);
  options.surface_offset_mm = 12;  // the joint lies behind the skin seen at its position
  MakeIkTargets(keypoints, observations, depth, NyuCameraIntrinsics(), 700, options, targets);
  EXPECT_DOUBLE_EQ(targets[0].uvd.z(), 712);
  EXPECT_EQ(targets[0].keypoint, 3);
  EXPECT_DOUBLE_EQ(targets[0].confidence, 0.9);
  EXPECT_FALSE(targets[1].has_depth);
  EXPECT_DOUBLE_EQ(targets[1].uvd.x(), 50);
  EXPECT_TRUE(targets[2].has_depth);
  // The hand's band elsewhere: everything becomes 2D.
  MakeIkTargets(keypoints, observations, depth, NyuCameraIntrinsics(), 1500, {}, targets);
  for (const IkTarget& target : targets) EXPECT_FALSE(target.has_depth);
  // Mismatched sizes and NaN are errors.
  EXPECT_THROW(MakeIkTargets({1}, observations, depth, NyuCameraIntrinsics(), 700, {}, targets), Error);
  EXPECT_THROW(MakeIkTargets({1}, {{{NAN, 1}, 1}}, depth, NyuCameraIntrinsics(), 700, {}, targets), Error);
}

TEST(MakeIkTargets, AddsAShareOfEachKeypointsRadiusBehindTheSkin) {
  const cv::Mat depth = HandPatch(700);
  const std::vector<int> keypoints = {3, 9};
  const std::vector<KeypointObservation> observations = {{{301, 201}, 1.0}, {{299, 199}, 1.0}};
  const std::vector<double> radii_mm = {4, 12};  // a fingertip, a knuckle
  DepthLookupOptions options;
  options.surface_offset_mm = 2;
  options.radius_offset_factor = 0.5;
  std::vector<IkTarget> targets;
  MakeIkTargets(keypoints, observations, depth, NyuCameraIntrinsics(), 700, options, targets, cv::Mat(), radii_mm);
  EXPECT_DOUBLE_EQ(targets[0].uvd.z(), 700 + 2 + 2);
  EXPECT_DOUBLE_EQ(targets[1].uvd.z(), 700 + 2 + 6);
  // Without radii the factor has nothing to scale; the constant offset alone.
  MakeIkTargets(keypoints, observations, depth, NyuCameraIntrinsics(), 700, options, targets);
  EXPECT_DOUBLE_EQ(targets[1].uvd.z(), 702);
  // One radius a keypoint, and a negative factor, are checked.
  EXPECT_THROW(MakeIkTargets(keypoints, observations, depth, NyuCameraIntrinsics(), 700, options, targets, cv::Mat(),
                             std::vector<double>{4}),
               Error);
  options.radius_offset_factor = -1;
  EXPECT_THROW(options.Check(), Error);
}

}  // namespace
}  // namespace handpose
