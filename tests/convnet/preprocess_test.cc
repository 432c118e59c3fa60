#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "handpose/convnet/heatmap_targets.h"
#include "handpose/convnet/preprocess_hand.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

CameraIntrinsics TestCamera() {
  CameraIntrinsics camera;
  camera.fx = camera.fy = 588.0;
  camera.cx = 320;
  camera.cy = 240;
  camera.width = 640;
  camera.height = 480;
  return camera;
}

TEST(HandCrop, SideShrinksWithDepthAndCoordinatesRoundTrip) {
  const CameraIntrinsics camera = TestCamera();
  const HandCrop near = MakeHandCrop(camera, {300, 200, 500}, {});
  const HandCrop far = MakeHandCrop(camera, {300, 200, 1000}, {});
  EXPECT_DOUBLE_EQ(near.side_px, 300 * 588.0 / 500);
  EXPECT_DOUBLE_EQ(far.side_px, near.side_px / 2);
  // The window's centre is the middle of the crop and of the heat map (between pixels for even sizes).
  EXPECT_TRUE(near.ImageToCrop({300, 200}).isApprox(Eigen::Vector2d(47.5, 47.5)));
  EXPECT_TRUE(near.ImageToGrid({300, 200}, 18).isApprox(Eigen::Vector2d(8.5, 8.5)));
  // The window's left edge is the crop's first pixel's left edge.
  EXPECT_NEAR(near.ImageToCrop({300 - near.side_px / 2, 200}).x(), -0.5, 1e-12);
  for (const Eigen::Vector2d& uv : {Eigen::Vector2d(250.25, 180.5), Eigen::Vector2d(0, 479), Eigen::Vector2d(639, 0)}) {
    EXPECT_TRUE(near.CropToImage(near.ImageToCrop(uv)).isApprox(uv, 1e-12));
    const Eigen::Vector2d heat = far.ImageToGrid(uv, 18);
    EXPECT_TRUE(far.GridToImage(heat, 18).isApprox(uv, 1e-12));
    // Crop and heat map cover the same square: crop (x + 0.5) / 96 == heat (x + 0.5) / 18.
    const Eigen::Vector2d crop = far.ImageToCrop(uv);
    EXPECT_NEAR((crop.x() + 0.5) / 96, (heat.x() + 0.5) / 18, 1e-12);
  }
  EXPECT_THROW(MakeHandCrop(camera, {300, 200, 0}, {}), Error);
}

// A flat disk (the "hand") of a given image radius at a given depth, on a far wall.
cv::Mat DiskScene(double depth_mm, double radius_px) {
  cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(3000));
  cv::circle(depth, cv::Point(320, 240), static_cast<int>(radius_px), cv::Scalar(depth_mm), cv::FILLED);
  return depth;
}

TEST(PreprocessHand, PyramidOfNormalisedLevelsIndependentOfDistance) {
  const CameraIntrinsics camera = TestCamera();
  // The same disk at 600 mm (radius 60 px) and 1200 mm (30 px): it covers the same crop pixels.
  const HandInput near = PreprocessHand(DiskScene(600, 60), camera, {320, 240, 600});
  const HandInput far = PreprocessHand(DiskScene(1200, 30), camera, {320, 240, 1200});
  ASSERT_EQ(near.pyramid.size(), 3u);
  for (int l = 0; l < 3; ++l) {
    EXPECT_EQ(near.pyramid[l].rows, 96 >> l);
    EXPECT_EQ(near.pyramid[l].cols, 96 >> l);
    EXPECT_EQ(near.pyramid[l].type(), CV_32FC1);
    const double difference = cv::norm(near.pyramid[l], far.pyramid[l], cv::NORM_L1) / near.pyramid[l].total();
    const double scale = cv::norm(near.pyramid[l], cv::NORM_L1) / near.pyramid[l].total();
    EXPECT_GT(scale, 0.05);
    // (The far disk is rasterised with half the pixels: its edge differs by up to a crop pixel.)
    EXPECT_LT(difference, 0.2 * scale) << "level " << l;
  }
  // Control: a window of fixed pixel size (the far crop as large in pixels as the near one) differs.
  PreprocessOptions fixed_pixels;
  fixed_pixels.crop_side_mm = 600;
  const HandInput wrong = PreprocessHand(DiskScene(1200, 30), camera, {320, 240, 1200}, fixed_pixels);
  EXPECT_GT(cv::norm(near.pyramid[0], wrong.pyramid[0], cv::NORM_L1), 0.5 * cv::norm(near.pyramid[0], cv::NORM_L1));
  // LCN leaves nothing in flat regions (the disk's middle, the background corner) and a contrast at
  // the edge: negative inside (the disk is nearer: smaller values), positive outside.
  const cv::Mat& level0 = near.pyramid[0];
  EXPECT_NEAR(level0.at<float>(48, 48), 0, 1e-4);
  EXPECT_NEAR(level0.at<float>(2, 2), 0, 1e-4);
  const int edge = static_cast<int>(47.5 + 60 / near.crop.side_px * 96);
  EXPECT_LT(level0.at<float>(48, edge - 1), -0.5);
  EXPECT_GT(level0.at<float>(48, edge + 2), 0.5);
}

TEST(PreprocessHand, MissingDepthAndOffImageReadAsBackground) {
  const CameraIntrinsics camera = TestCamera();
  cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(0));  // no readings at all
  PreprocessOptions options;
  options.levels = 1;
  options.lcn_kernel = 1;  // G = identity: LCN output is 0 exactly where the input is flat
  const HandInput input = PreprocessHand(depth, camera, {5, 5, 700}, options);
  EXPECT_EQ(cv::countNonZero(input.pyramid[0] != 0), 0);
  EXPECT_THROW(PreprocessHand(cv::Mat(10, 10, CV_8UC1), camera, {5, 5, 700}), Error);
  options.levels = 3;
  options.input_size = 95;  // not divisible by 4
  EXPECT_THROW(options.Check(), Error);
  EXPECT_EQ(PreprocessOptions::FromJson(PreprocessOptions().ToJson()).ToJson(), PreprocessOptions().ToJson());
}

TEST(HeatmapTargets, GaussiansPeakAtTheKeypoints) {
  const std::vector<float> maps = MakeHeatmapTargets({{3, 5}, {10.5, 0}}, 18, 1.0);
  ASSERT_EQ(maps.size(), 2u * 18 * 18);
  EXPECT_FLOAT_EQ(maps[5 * 18 + 3], 1.0f);
  EXPECT_FLOAT_EQ(maps[5 * 18 + 4], std::exp(-0.5f));
  EXPECT_FLOAT_EQ(maps[4 * 18 + 3], maps[6 * 18 + 3]);
  const float* second = maps.data() + 18 * 18;
  EXPECT_FLOAT_EQ(second[10], std::exp(-0.125f));
  EXPECT_FLOAT_EQ(second[10], second[11]);
  EXPECT_LT(second[17 * 18 + 10], 1e-30f);
  EXPECT_THROW(MakeHeatmapTargets({{1, 1}}, 18, 0), Error);
}

}  // namespace
}  // namespace handpose
