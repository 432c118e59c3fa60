#include "handpose/track/convert_sensor_depth.h"

#include <gtest/gtest.h>

#include <vector>

#include "handpose/core/error.h"

namespace handpose {
namespace {

TEST(ConvertSensorDepth, CopiesMillimetreRowsAndSkipsTheStridePadding) {
  SensorDepthLayout layout;
  layout.width = 3;
  layout.height = 2;
  layout.stride_bytes = 8;  // one padding value a row
  const std::vector<std::uint16_t> raw = {100, 200, 300, 9999, 400, 0, 600, 9999};
  cv::Mat depth;
  ConvertSensorDepth(raw.data(), layout, depth);
  ASSERT_EQ(depth.type(), CV_16UC1);
  ASSERT_EQ(depth.cols, 3);
  ASSERT_EQ(depth.rows, 2);
  EXPECT_EQ(depth.at<std::uint16_t>(0, 0), 100);
  EXPECT_EQ(depth.at<std::uint16_t>(0, 2), 300);
  EXPECT_EQ(depth.at<std::uint16_t>(1, 0), 400);
  EXPECT_EQ(depth.at<std::uint16_t>(1, 1), 0);
  EXPECT_EQ(depth.at<std::uint16_t>(1, 2), 600);
}

TEST(ConvertSensorDepth, ConvertsHundredMicronUnitsAndUndoesMirroring) {
  SensorDepthLayout layout;
  layout.width = 3;
  layout.height = 1;
  layout.stride_bytes = 6;
  layout.unit_mm = 0.1;
  layout.mirrored = true;
  const std::vector<std::uint16_t> raw = {5004, 0, 65535};  // 500.4 mm, none, 6553.5 mm
  cv::Mat depth;
  ConvertSensorDepth(raw.data(), layout, depth);
  EXPECT_EQ(depth.at<std::uint16_t>(0, 0), 6554);
  EXPECT_EQ(depth.at<std::uint16_t>(0, 1), 0);
  EXPECT_EQ(depth.at<std::uint16_t>(0, 2), 500);
}

TEST(ConvertSensorDepth, ReusesTheOutputBuffer) {
  SensorDepthLayout layout;
  layout.width = 4;
  layout.height = 4;
  layout.stride_bytes = 8;
  const std::vector<std::uint16_t> raw(16, 700);
  cv::Mat depth;
  ConvertSensorDepth(raw.data(), layout, depth);
  const void* buffer = depth.data;
  ConvertSensorDepth(raw.data(), layout, depth);
  EXPECT_EQ(depth.data, buffer);
}

TEST(ConvertSensorDepth, RejectsAStrideShorterThanARow) {
  SensorDepthLayout layout;
  layout.width = 4;
  layout.height = 1;
  layout.stride_bytes = 6;
  const std::vector<std::uint16_t> raw(4, 1);
  cv::Mat depth;
  EXPECT_THROW(ConvertSensorDepth(raw.data(), layout, depth), Error);
}

}  // namespace
}  // namespace handpose
