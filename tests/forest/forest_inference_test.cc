// Forest inference options on hand-made trees whose answers are known: the early exit on clear
// background, strided evaluation with nearest-neighbour filling, and the boundary refinement.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"
#include "handpose/forest/decision_forest.h"

namespace handpose {
namespace {

constexpr float kFarNearBoundaryMm = 1000;

// A tree of one split: pixels farther than 1 m get far_probability, nearer ones near_probability. The
// feature reads far outside the image (the background constant), so f = kBackgroundDepthMm - d.
DecisionTree FarNearTree(float far_probability, float near_probability) {
  DecisionTree tree;
  tree.nodes.resize(3);
  tree.nodes[0].feature.kind = FeatureKind::kDepthDifference;
  tree.nodes[0].feature.du1 = 1e9f;
  tree.nodes[0].feature.threshold = kBackgroundDepthMm - kFarNearBoundaryMm;  // f < t  <=>  d > 1 m
  tree.nodes[0].left = 1;
  tree.nodes[0].right = 2;
  tree.nodes[1].hand_probability = far_probability;
  tree.nodes[2].hand_probability = near_probability;
  return tree;
}

DecisionForest ThreeTrees() {
  return DecisionForest({FarNearTree(0.01f, 0.9f), FarNearTree(0.0f, 0.8f), FarNearTree(0.6f, 0.7f)});
}

// A wall at 1.5 m, a disc at 0.6 m and a pixel without a reading.
cv::Mat DiscScene() {
  cv::Mat depth(60, 80, CV_16UC1, cv::Scalar(1500));
  cv::circle(depth, cv::Point(41, 29), 17, cv::Scalar(600), cv::FILLED);
  depth.at<std::uint16_t>(30, 10) = 0;
  return depth;
}

TEST(ForestInference, EarlyExitTakesTheMeanOfTheTreesThatAgreeOnBackground) {
  const DecisionForest forest = ThreeTrees();
  const cv::Mat depth = DiscScene();
  ForestInferenceOptions every_tree, exit_after_two, exit_after_one;
  every_tree.early_exit_trees = 0;
  exit_after_two.early_exit_trees = 2;
  exit_after_one.early_exit_trees = 1;
  const cv::Mat all = forest.HandProbability(depth, every_tree);
  const cv::Mat two = forest.HandProbability(depth, exit_after_two);
  const cv::Mat one = forest.HandProbability(depth, exit_after_one);
  // Wall: every tree, (0.01 + 0 + 0.6) / 3; the first two agree on background, (0.01 + 0) / 2; the
  // first alone, 0.01.
  EXPECT_FLOAT_EQ(all.at<float>(5, 5), (0.01f + 0.0f + 0.6f) / 3);
  EXPECT_FLOAT_EQ(two.at<float>(5, 5), 0.005f);
  EXPECT_FLOAT_EQ(one.at<float>(5, 5), 0.01f);
  // Disc: no tree calls it background, so all three are always evaluated.
  for (const cv::Mat* p : {&all, &two, &one}) EXPECT_FLOAT_EQ(p->at<float>(29, 41), 0.8f);
  for (const cv::Mat* p : {&all, &two, &one}) EXPECT_EQ(p->at<float>(30, 10), 0.0f) << "no reading";
}

TEST(ForestInference, StridedEvaluationFillsEachBlockFromItsTopLeftPixel) {
  const DecisionForest forest = ThreeTrees();
  const cv::Mat depth = DiscScene();
  ForestInferenceOptions full, strided;
  strided.stride = 4;
  const cv::Mat exact = forest.HandProbability(depth, full);
  const cv::Mat coarse = forest.HandProbability(depth, strided);
  ASSERT_EQ(coarse.size(), depth.size());
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float expected = depth.at<std::uint16_t>(v, u) == 0 ? 0.0f : exact.at<float>(v - v % 4, u - u % 4);
      ASSERT_EQ(coarse.at<float>(v, u), expected) << "at (" << u << ", " << v << ")";
    }
  }
  EXPECT_GT(cv::norm(coarse, exact, cv::NORM_INF), 0.5) << "the disc's outline is blocky";
}

TEST(ForestInference, BoundaryRefinementRecoversTheFullResolutionOutline) {
  const DecisionForest forest = ThreeTrees();
  const cv::Mat depth = DiscScene();
  const cv::Mat exact = forest.HandProbability(depth, {});
  ForestInferenceOptions refined;
  refined.stride = 4;
  refined.refine_boundaries = true;
  refined.refine_stride = 1;
  // Every block that straddles the disc's edge has a neighbour on the other side, so the refined map
  // is the full-resolution one.
  EXPECT_EQ(cv::norm(forest.HandProbability(depth, refined), exact, cv::NORM_INF), 0.0);
  refined.refine_stride = 2;
  const cv::Mat half = forest.HandProbability(depth, refined);
  refined.refine_boundaries = false;
  const cv::Mat none = forest.HandProbability(depth, refined);
  EXPECT_LT(cv::countNonZero(cv::abs(half - exact) > 0.1), cv::countNonZero(cv::abs(none - exact) > 0.1));
}

TEST(ForestInference, ThePerFrameFormReusesTheCallersBuffer) {
  const DecisionForest forest = ThreeTrees();
  const cv::Mat depth = DiscScene();
  ForestInferenceOptions options;
  options.stride = 4;
  cv::Mat probability;
  forest.HandProbability(depth, options, probability);
  const uchar* buffer = probability.data;
  forest.HandProbability(depth, options, probability);
  EXPECT_EQ(probability.data, buffer);
  EXPECT_EQ(cv::norm(probability, forest.HandProbability(depth, options), cv::NORM_INF), 0.0);
}

// A camera with half NYU's focal length sees the disc's edge at half the pixels: a feature reading
// 30 px right of the pixel at NYU's camera (an offset of 18,000 pixel-mm at 0.6 m) reads 15 px right
// with offset_scale 0.5.
TEST(ForestInference, OffsetsScaleWithTheCamerasFocalLength) {
  DecisionTree tree;
  tree.nodes.resize(3);
  tree.nodes[0].feature.kind = FeatureKind::kDepthDifference;
  tree.nodes[0].feature.du1 = 18000;
  tree.nodes[0].feature.threshold = 100;  // f < 100 mm: the pixel 30 (or 15) px right is on the disc too
  tree.nodes[0].left = 1;
  tree.nodes[0].right = 2;
  tree.nodes[1].hand_probability = 1.0f;
  tree.nodes[2].hand_probability = 0.0f;
  const DecisionForest forest({tree});
  const cv::Mat depth = DiscScene();  // disc centre (41, 29), radius 17
  ForestInferenceOptions options;
  options.early_exit_trees = 0;
  // The disc's pixel at u = 36: 30 px right (u = 66) is the wall, 15 px right (u = 51) the disc.
  EXPECT_EQ(forest.HandProbability(depth, options).at<float>(29, 36), 0.0f);
  options.offset_scale = 0.5f;
  EXPECT_EQ(forest.HandProbability(depth, options).at<float>(29, 36), 1.0f);
  CameraIntrinsics half = NyuCameraIntrinsics();
  half.fx /= 2;
  EXPECT_FLOAT_EQ(ForestOffsetScale(half), 0.5f);
  EXPECT_FLOAT_EQ(ForestOffsetScale(NyuCameraIntrinsics()), 1.0f);
}

TEST(ForestInference, OptionsOutOfRangeAreRejected) {
  ForestInferenceOptions options;
  options.stride = 2;
  options.refine_stride = 4;
  EXPECT_THROW(options.Check(), Error);
  options.refine_stride = 1;
  options.early_exit_probability = 0.5f;
  EXPECT_THROW(options.Check(), Error);
  options.early_exit_probability = 0.02f;
  options.early_exit_trees = -1;
  EXPECT_THROW(options.Check(), Error);
  options.early_exit_trees = 2;
  options.offset_scale = 0;
  EXPECT_THROW(options.Check(), Error);
}

}  // namespace
}  // namespace handpose
