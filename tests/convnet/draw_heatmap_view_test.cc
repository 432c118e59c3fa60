#include "handpose/convnet/draw_heatmap_view.h"

#include <gtest/gtest.h>

#include <vector>

#include <opencv2/core.hpp>

#include "handpose/core/error.h"

namespace handpose {
namespace {

// The crop in grey, enlarged; the true keypoint green and the peak red at their heat-map pixels'
// centres; the rest of the crop untouched.
TEST(DrawHeatmapView, DrawsTruthAndPeaksWhereTheyAre) {
  const cv::Mat crop(96, 96, CV_32FC1, cv::Scalar(0.5));
  const std::vector<Eigen::Vector2d> truth = {{3, 4}}, predicted = {{12, 14}};
  HeatmapViewOptions options;
  options.label_keypoints = false;
  const cv::Mat picture = DrawHeatmapView(crop, truth, predicted, 18, options);
  ASSERT_EQ(picture.type(), CV_8UC3);
  ASSERT_EQ(picture.rows, 4 * 96);
  ASSERT_EQ(picture.cols, 4 * 96);
  // Heat-map pixel x of 18 spans 384 / 18 picture pixels; its centre is at (x + 0.5) of that.
  const double cell = 384.0 / 18;
  const auto at = [&](const Eigen::Vector2d& uv) {
    return picture.at<cv::Vec3b>(static_cast<int>((uv.y() + 0.5) * cell), static_cast<int>((uv.x() + 0.5) * cell));
  };
  EXPECT_EQ(at(truth[0]), cv::Vec3b(40, 200, 40));
  EXPECT_EQ(at(predicted[0]), cv::Vec3b(40, 40, 230));
  EXPECT_EQ(picture.at<cv::Vec3b>(370, 10), cv::Vec3b(128, 128, 128));
}

TEST(DrawHeatmapView, RefusesBadInput) {
  const std::vector<Eigen::Vector2d> one = {{1, 1}}, two = {{1, 1}, {2, 2}};
  EXPECT_THROW(DrawHeatmapView(cv::Mat(96, 96, CV_8UC1, cv::Scalar(0)), one, one, 18), Error);
  EXPECT_THROW(DrawHeatmapView(cv::Mat(96, 90, CV_32FC1, cv::Scalar(0)), one, one, 18), Error);
  EXPECT_THROW(DrawHeatmapView(cv::Mat(96, 96, CV_32FC1, cv::Scalar(0)), one, two, 18), Error);
  EXPECT_THROW(DrawHeatmapView(cv::Mat(96, 96, CV_32FC1, cv::Scalar(0)), one, one, 0), Error);
  HeatmapViewOptions options;
  options.enlargement = 0;
  EXPECT_THROW(DrawHeatmapView(cv::Mat(96, 96, CV_32FC1, cv::Scalar(0)), one, one, 18, options), Error);
}

}  // namespace
}  // namespace handpose
