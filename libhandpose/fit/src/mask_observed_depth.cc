#include "handpose/fit/mask_observed_depth.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"

namespace handpose {

ObservedHand MaskObservedDepth(const cv::Mat& depth, const cv::Mat& hand_mask, const CameraIntrinsics& camera,
                               double margin_mm, double region_margin) {
  CheckInput(depth.type() == CV_16UC1, "fit", "observed depth must be CV_16UC1 millimetres");
  CheckInput(hand_mask.type() == CV_8UC1 && hand_mask.size() == depth.size(), "fit",
             "the hand mask must be CV_8UC1 of the depth's size");
  CheckInput(margin_mm >= 0 && region_margin >= 0, "fit", "margins must be >= 0");
  ObservedHand observed;
  observed.depth = cv::Mat(depth.size(), CV_32FC1, cv::Scalar(0));
  const cv::Mat hand = (hand_mask > 0) & (depth > 0);
  observed.hand_pixels = cv::countNonZero(hand);
  if (observed.hand_pixels == 0) return observed;
  std::vector<std::uint16_t> depths;
  depths.reserve(static_cast<std::size_t>(observed.hand_pixels));
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      if (hand.at<std::uint8_t>(v, u)) depths.push_back(depth.at<std::uint16_t>(v, u));
    }
  }
  std::nth_element(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2), depths.end());
  observed.median_depth_mm = depths[depths.size() / 2];
  const int radius = static_cast<int>(std::lround(margin_mm * camera.fx / observed.median_depth_mm));
  cv::Mat near_hand;  // a new image: dilating into a header of `hand` would change the hand too
  if (radius > 0) {
    cv::dilate(hand, near_hand, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1)));
  } else {
    near_hand = hand;
  }
  // Near the hand in the image and in depth: compared as depth (the margin forgives a mask a few
  // pixels too small). Every other pixel with a reading is something that is not the hand, kept as
  // -(depth - margin) (see DepthRenderer::ScoreTiles): a model drawn clearly in front of it would have
  // been seen there and pays, a model behind it is hidden and does not.
  const double nearest = *std::min_element(depths.begin(), depths.end()) - margin_mm;
  const double farthest = *std::max_element(depths.begin(), depths.end()) + margin_mm;
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const std::uint16_t d = depth.at<std::uint16_t>(v, u);
      if (d == 0) continue;
      const bool near = near_hand.at<std::uint8_t>(v, u) && d >= nearest && d <= farthest;
      observed.depth.at<float>(v, u) = near ? static_cast<float>(d) : -static_cast<float>(std::max(1.0, d - margin_mm));
    }
  }
  const cv::Rect box = cv::boundingRect(hand);
  const int grow_x = static_cast<int>(std::lround(region_margin * box.width));
  const int grow_y = static_cast<int>(std::lround(region_margin * box.height));
  observed.region = cv::Rect(box.x - grow_x, box.y - grow_y, box.width + 2 * grow_x, box.height + 2 * grow_y) &
                    cv::Rect(0, 0, depth.cols, depth.rows);
  return observed;
}

}  // namespace handpose
