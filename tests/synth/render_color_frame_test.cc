#include "handpose/synth/render_color_frame.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"

namespace handpose {
namespace {

// Centroid (u) of the strongly red pixels.
double RedCentroidU(const cv::Mat& rgb) {
  double sum = 0, count = 0;
  for (int v = 0; v < rgb.rows; ++v) {
    for (int u = 0; u < rgb.cols; ++u) {
      const cv::Vec3b c = rgb.at<cv::Vec3b>(v, u);
      if (c[0] > 120 && c[1] < 70 && c[2] < 70) sum += u, ++count;
    }
  }
  return count > 0 ? sum / count : -1;
}

TEST(RenderColorFrame, PaintsTheHandAndShiftsItByTheParallax) {
  CameraIntrinsics camera{100, 100, 40, 30, 80, 60, 1.0};
  cv::Mat depth(60, 80, CV_32FC1, cv::Scalar(2000));
  cv::Mat hand(60, 80, CV_8UC1, cv::Scalar(0));
  const cv::Rect square(30, 20, 20, 20);
  depth(square).setTo(500);
  hand(square).setTo(255);
  ColorFrameOptions options = ColorFrameOptions::Aligned();
  options.distractor = false;
  Rng rng(3);
  const cv::Mat aligned = RenderColorFrame(depth, hand, camera, options, rng);
  ASSERT_EQ(aligned.type(), CV_8UC3);
  EXPECT_NEAR(RedCentroidU(aligned), 39.5, 0.3) << "the paint on the hand";
  // A colour camera 25 mm to the right, registered for 800 mm: the hand at 500 mm moves by
  // fx b (1/800 - 1/500) = -1.875 px.
  options.baseline_mm = 25;
  Rng same(3);
  const cv::Mat misaligned = RenderColorFrame(depth, hand, camera, options, same);
  EXPECT_NEAR(RedCentroidU(misaligned) - RedCentroidU(aligned), -2.0, 0.3);
  Rng again(3);
  const cv::Mat difference = cv::abs(misaligned - RenderColorFrame(depth, hand, camera, options, again));
  EXPECT_EQ(cv::countNonZero(difference.reshape(1)), 0) << "a seed gives the same frame";
  EXPECT_THROW(RenderColorFrame(depth(cv::Rect(0, 0, 40, 30)), hand, camera, options, rng), Error);
  options.focal_scale = 0;
  EXPECT_THROW(RenderColorFrame(depth, hand, camera, options, rng), Error);
}

}  // namespace
}  // namespace handpose
