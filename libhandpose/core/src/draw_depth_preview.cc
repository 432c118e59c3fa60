#include "handpose/core/draw_depth_preview.h"

#include <opencv2/imgproc.hpp>

#include "handpose/core/depth_image.h"
#include "handpose/core/nyu_joints.h"

namespace handpose {

cv::Mat DrawDepthPreview(const cv::Mat& depth, const cv::Mat& mask, const JointFrame& keypoints) {
  CheckDepthImage(depth, "DrawDepthPreview");
  double low = 0, high = 0;
  cv::minMaxLoc(depth, &low, &high, nullptr, nullptr, depth > 0);
  cv::Mat grey(depth.size(), CV_8UC1, cv::Scalar(0));
  if (high > low) {
    cv::Mat scaled;
    depth.convertTo(scaled, CV_32F);
    scaled = 255.0 - (scaled - low) * (215.0 / (high - low));  // near bright, far darker, nothing black
    scaled.convertTo(grey, CV_8U);
    grey.setTo(0, depth == 0);
  }
  cv::Mat picture;
  cv::cvtColor(grey, picture, cv::COLOR_GRAY2BGR);
  if (!mask.empty()) {
    std::vector<std::vector<cv::Point>> outlines;
    cv::findContours(mask.clone(), outlines, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    cv::drawContours(picture, outlines, -1, cv::Scalar(0, 200, 255), 1);
  }
  const auto point = [&](int j) { return cv::Point2d(keypoints(j, 0), keypoints(j, 1)); };
  if (keypoints.rows() == kNyuJointCount) {
    // Each finger's chain, tip to base (six keypoints a finger), then to the palm's centre.
    for (int finger = 0; finger < 5; ++finger) {
      for (int k = 0; k < 5; ++k) cv::line(picture, point(6 * finger + k), point(6 * finger + k + 1), cv::Scalar(80, 220, 80), 1, cv::LINE_AA);
      cv::line(picture, point(6 * finger + 5), point(34), cv::Scalar(80, 220, 80), 1, cv::LINE_AA);
    }
  }
  for (Eigen::Index j = 0; j < keypoints.rows(); ++j) {
    cv::circle(picture, point(static_cast<int>(j)), 2, cv::Scalar(40, 40, 230), -1, cv::LINE_AA);
  }
  return picture;
}

}  // namespace handpose
