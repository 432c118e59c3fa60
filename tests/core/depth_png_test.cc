#include "handpose/core/depth_png.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "handpose/core/camera_presets.h"
#include "handpose/core/depth_image.h"
#include "handpose/core/error.h"
#include "handpose/core/png_io.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

using testing::MissingSharedData;
using testing::SharedDataFile;
using testing::TempDir;

cv::Mat RandomDepth(int rows, int cols) {
  cv::Mat depth(rows, cols, CV_16UC1);
  cv::randu(depth, cv::Scalar(0), cv::Scalar(65536));
  return depth;
}

TEST(DepthPng, Grey16AndNyuPackedRoundTrip) {
  TempDir dir;
  const cv::Mat depth = RandomDepth(48, 64);
  for (DepthPngEncoding encoding : {DepthPngEncoding::kGrey16, DepthPngEncoding::kNyuPacked}) {
    WriteDepthPng(dir / "d.png", depth, encoding);
    EXPECT_EQ(cv::norm(ReadDepthPng(dir / "d.png"), depth, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(ReadDepthPng(dir / "d.png", encoding), depth, cv::NORM_INF), 0);
  }
}

TEST(DepthPng, NyuPackingPutsHighByteInGreenLowByteInBlue) {
  TempDir dir;
  cv::Mat depth(1, 2, CV_16UC1);
  depth.at<std::uint16_t>(0, 0) = 0x0123;
  depth.at<std::uint16_t>(0, 1) = 1999;
  WriteDepthPng(dir / "d.png", depth, DepthPngEncoding::kNyuPacked);
  const cv::Mat rgb = ReadPng(dir / "d.png");
  ASSERT_EQ(rgb.type(), CV_8UC3);
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0x01, 0x23));
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 1), cv::Vec3b(0, 1999 >> 8, 1999 & 0xff));
}

TEST(DepthPng, RealNyuFrameDecodesToTheDatasetsDepthRange) {
  const auto path = SharedDataFile("nyu/depth_1_0000001.png");
  if (!path) GTEST_SKIP() << MissingSharedData("nyu/depth_1_0000001.png");
  const cv::Mat depth = ReadDepthPng(*path, NyuCameraIntrinsics());
  ASSERT_EQ(depth.type(), CV_16UC1);
  ASSERT_EQ(depth.cols, 640);
  ASSERT_EQ(depth.rows, 480);
  double low = 0, high = 0;
  cv::minMaxLoc(depth, &low, &high, nullptr, nullptr, depth > 0);
  EXPECT_EQ(low, 731);
  EXPECT_EQ(high, 2001);
  EXPECT_GT(CountValidDepth(depth), 640 * 480 / 2);
}

TEST(DepthPng, Sr305CountsConvertToMillimetres) {
  const auto path = SharedDataFile("sr305/20210326-231615_0.png");
  if (!path) GTEST_SKIP() << MissingSharedData("sr305/20210326-231615_0.png");
  const cv::Mat raw = ReadDepthPng(*path);
  const cv::Mat mm = ReadDepthPng(*path, Sr305CameraIntrinsics());
  ASSERT_EQ(raw.size(), mm.size());
  int checked = 0;
  for (int y = 0; y < raw.rows; y += 7) {
    for (int x = 0; x < raw.cols; x += 7) {
      const int counts = raw.at<std::uint16_t>(y, x);
      EXPECT_NEAR(mm.at<std::uint16_t>(y, x), counts * 0.125, 0.5);
      checked += counts > 0;
    }
  }
  EXPECT_GT(checked, 100) << "the SR305 frame should hold a hand";
  double high = 0;
  cv::minMaxLoc(mm, nullptr, &high);
  EXPECT_LT(high, 2000) << "1/8 mm counts read as millimetres would exceed the sensor range";
}

TEST(DepthPng, WrongEncodingIsAClearError) {
  TempDir dir;
  WriteDepthPng(dir / "grey.png", RandomDepth(4, 4), DepthPngEncoding::kGrey16);
  WritePng(dir / "grey8.png", cv::Mat(4, 4, CV_8UC1, cv::Scalar(3)));
  EXPECT_THROW(ReadDepthPng(dir / "grey.png", DepthPngEncoding::kNyuPacked), Error);
  try {
    ReadDepthPng(dir / "grey8.png");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("grey8.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("8-bit 1-channel"), std::string::npos) << e.what();
  }
}

TEST(DepthPng, SizeMustMatchTheCamera) {
  TempDir dir;
  WriteDepthPng(dir / "small.png", RandomDepth(120, 160));
  try {
    ReadDepthPng(dir / "small.png", NyuCameraIntrinsics());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("160x120"), std::string::npos) << e.what();
  }
}

TEST(DepthPng, WritingRefusesNonDepthImages) {
  TempDir dir;
  EXPECT_THROW(WriteDepthPng(dir / "a.png", cv::Mat(4, 4, CV_32FC1, cv::Scalar(1))), Error);
  EXPECT_THROW(WriteDepthPng(dir / "b.png", cv::Mat()), Error);
}

TEST(DepthPng, RealNyuColourFrameReadsAsBgr) {
  const auto path = SharedDataFile("nyu/rgb_1_0000001.png");
  if (!path) GTEST_SKIP() << MissingSharedData("nyu/rgb_1_0000001.png");
  const cv::Mat bgr = ReadColorPng(*path);
  EXPECT_EQ(bgr.type(), CV_8UC3);
  EXPECT_EQ(bgr.size(), cv::Size(640, 480));
  const cv::Mat rgb = ReadPng(*path);
  EXPECT_EQ(bgr.at<cv::Vec3b>(240, 320)[0], rgb.at<cv::Vec3b>(240, 320)[2]);
}

// NYU's packed depth has a red channel of 0; its colour frames beside the depth are not depth.
TEST(DepthPng, AColourImageIsNotReadAsPackedDepth) {
  TempDir dir;
  WriteColorPng(dir / "colour.png", cv::Mat(4, 4, CV_8UC3, cv::Scalar(10, 20, 230)));
  try {
    ReadDepthPng(dir / "colour.png");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("colour.png: not NYU's packed depth"), std::string::npos) << e.what();
  }
  const auto path = SharedDataFile("nyu/rgb_1_0000001.png");
  if (!path) GTEST_SKIP() << MissingSharedData("nyu/rgb_1_0000001.png");
  EXPECT_THROW(ReadDepthPng(*path, NyuCameraIntrinsics()), Error);
}

// A BGR picture goes out as RGB (what viewers show as drawn) and comes back as the same BGR.
TEST(DepthPng, ColourPicturesAreWrittenAsRgb) {
  TempDir dir;
  const cv::Mat bgr(2, 3, CV_8UC3, cv::Scalar(10, 20, 230));  // red in BGR
  WriteColorPng(dir / "red.png", bgr);
  EXPECT_EQ(ReadPng(dir / "red.png").at<cv::Vec3b>(1, 2), cv::Vec3b(230, 20, 10)) << "file order is RGB";
  EXPECT_EQ(cv::norm(ReadColorPng(dir / "red.png"), bgr, cv::NORM_INF), 0);
  EXPECT_THROW(WriteColorPng(dir / "grey.png", cv::Mat(2, 2, CV_8UC1, cv::Scalar(0))), Error);
}

TEST(DepthImage, UnitConversionRoundsAndSaturates) {
  cv::Mat raw(1, 3, CV_16UC1);
  raw.at<std::uint16_t>(0, 0) = 8;
  raw.at<std::uint16_t>(0, 1) = 13;  // 1.625 mm -> 2
  raw.at<std::uint16_t>(0, 2) = 65535;
  const cv::Mat mm = ConvertDepthUnitsToMillimetres(raw, 0.125);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 0), 1);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 1), 2);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 2), 8192);
  EXPECT_EQ(ConvertDepthUnitsToMillimetres(raw, 10).at<std::uint16_t>(0, 2), 65535);
  EXPECT_THROW(ConvertDepthUnitsToMillimetres(raw, 0), Error);
  EXPECT_THROW(ConvertDepthUnitsToMillimetres(raw, std::nan("")), Error);
}

}  // namespace
}  // namespace handpose
