#include "handpose/calib/fuse_depth_frames.h"

#include <algorithm>
#include <cstdint>
#include <string>

#include "handpose/core/error.h"

namespace handpose {

cv::Mat FuseDepthFrames(const std::vector<cv::Mat>& frames) {
  constexpr const char* kContext = "FuseDepthFrames";
  CheckInput(!frames.empty(), kContext, "no frames");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string which = "frame " + std::to_string(i + 1);
    CheckInput(frames[i].type() == CV_16UC1 && !frames[i].empty(), kContext, which + " is not a CV_16UC1 depth image");
    CheckInput(frames[i].size() == frames[0].size(), kContext,
               which + " is " + std::to_string(frames[i].cols) + "x" + std::to_string(frames[i].rows) +
                   ", frame 1 is " + std::to_string(frames[0].cols) + "x" + std::to_string(frames[0].rows));
  }
  if (frames.size() == 1) return frames[0].clone();
  const std::size_t needed = (frames.size() + 1) / 2;
  cv::Mat fused(frames[0].size(), CV_16UC1, cv::Scalar(0));
  std::vector<std::uint16_t> readings;
  readings.reserve(frames.size());
  for (int v = 0; v < fused.rows; ++v) {
    for (int u = 0; u < fused.cols; ++u) {
      readings.clear();
      for (const cv::Mat& frame : frames) {
        const std::uint16_t d = frame.at<std::uint16_t>(v, u);
        if (d > 0) readings.push_back(d);
      }
      if (readings.size() < needed) continue;
      const std::size_t middle = (readings.size() - 1) / 2;
      std::nth_element(readings.begin(), readings.begin() + static_cast<std::ptrdiff_t>(middle), readings.end());
      fused.at<std::uint16_t>(v, u) = readings[middle];
    }
  }
  return fused;
}

}  // namespace handpose
