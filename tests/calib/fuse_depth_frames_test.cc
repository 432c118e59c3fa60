#include "handpose/calib/fuse_depth_frames.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "handpose/core/error.h"

namespace handpose {
namespace {

TEST(FuseDepthFrames, MedianOfReadingsWhereHalfTheFramesRead) {
  std::vector<cv::Mat> frames;
  const std::uint16_t values[3][3] = {{1000, 0, 0}, {1010, 0, 500}, {990, 700, 0}};  // frames x pixels
  for (const auto& frame_values : values) {
    cv::Mat frame(1, 3, CV_16UC1);
    for (int u = 0; u < 3; ++u) frame.at<std::uint16_t>(0, u) = frame_values[u];
    frames.push_back(frame);
  }
  const cv::Mat fused = FuseDepthFrames(frames);
  EXPECT_EQ(fused.at<std::uint16_t>(0, 0), 1000);
  EXPECT_EQ(fused.at<std::uint16_t>(0, 1), 0);  // one reading of three: dropped
  EXPECT_EQ(fused.at<std::uint16_t>(0, 2), 0);
  frames.pop_back();                                 // two frames: one reading of two is enough
  EXPECT_EQ(FuseDepthFrames(frames).at<std::uint16_t>(0, 2), 500);
  EXPECT_EQ(FuseDepthFrames(frames).at<std::uint16_t>(0, 0), 1000);  // lower middle
}

TEST(FuseDepthFrames, BadFramesAreErrors) {
  EXPECT_THROW(FuseDepthFrames({}), Error);
  try {
    FuseDepthFrames({cv::Mat(4, 4, CV_16UC1, cv::Scalar(1)), cv::Mat(4, 5, CV_16UC1, cv::Scalar(1))});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 2 is 5x4"), std::string::npos) << e.what();
  }
  EXPECT_THROW(FuseDepthFrames({cv::Mat(4, 4, CV_32FC1, cv::Scalar(1))}), Error);
}

}  // namespace
}  // namespace handpose
