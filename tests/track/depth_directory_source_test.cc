#include "handpose/track/depth_directory_source.h"

#include <gtest/gtest.h>

#include "handpose/core/camera_presets.h"
#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

CameraIntrinsics TinyCamera() {
  CameraIntrinsics camera = NyuCameraIntrinsics();
  camera.width = 8;
  camera.height = 6;
  camera.cx = 4;
  camera.cy = 3;
  return camera;
}

cv::Mat ConstantDepth(int rows, int cols, int mm) { return cv::Mat(rows, cols, CV_16UC1, cv::Scalar(mm)); }

TEST(DepthDirectorySource, ReadsOneCameraOfAnNyuDatasetInFrameOrder) {
  testing::TempDir dir;
  for (int frame : {3, 1, 2}) {
    WriteDepthPng(dir / DatasetFrameFileName(FrameKind::kDepth, 1, frame), ConstantDepth(6, 8, 500 + frame),
                  DepthPngEncoding::kNyuPacked);
    WriteDepthPng(dir / DatasetFrameFileName(FrameKind::kDepth, 2, frame), ConstantDepth(6, 8, 900 + frame));
    WriteDepthPng(dir / DatasetFrameFileName(FrameKind::kSynthDepth, 1, frame), ConstantDepth(6, 8, 1));
  }
  DepthDirectoryOptions options;
  options.nyu_camera = 2;
  DepthDirectorySource source(dir.path(), TinyCamera(), options);
  EXPECT_TRUE(source.is_nyu_dataset());
  ASSERT_EQ(source.FrameCount(), 3);
  for (int frame = 1; frame <= 3; ++frame) {
    const auto read = source.Next();
    ASSERT_TRUE(read.has_value());
    EXPECT_EQ(read->number, frame);
    EXPECT_TRUE(read->error.empty());
    EXPECT_EQ(read->depth.at<std::uint16_t>(0, 0), 900 + frame);
  }
  EXPECT_FALSE(source.Next().has_value());
}

TEST(DepthDirectorySource, ReadsAPlainDirectoryInNameOrderFromTheFirstFrameAskedFor) {
  testing::TempDir dir;
  WriteDepthPng(dir / "b.png", ConstantDepth(6, 8, 20));
  WriteDepthPng(dir / "a.png", ConstantDepth(6, 8, 10));
  WriteDepthPng(dir / "c.png", ConstantDepth(6, 8, 30), DepthPngEncoding::kNyuPacked);
  DepthDirectoryOptions options;
  options.first = 2;
  options.count = 5;
  DepthDirectorySource source(dir.path(), TinyCamera(), options);
  EXPECT_FALSE(source.is_nyu_dataset());
  ASSERT_EQ(source.FrameCount(), 2);
  auto frame = source.Next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->name, "b.png");
  EXPECT_EQ(frame->number, 2);
  EXPECT_EQ(frame->depth.at<std::uint16_t>(1, 1), 20);
  frame = source.Next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->depth.at<std::uint16_t>(1, 1), 30);
  EXPECT_FALSE(source.Next().has_value());
}

TEST(DepthDirectorySource, ABadFrameComesBackWithItsErrorAndTheStreamGoesOn) {
  testing::TempDir dir;
  WriteDepthPng(dir / "a.png", ConstantDepth(5, 8, 10));  // wrong size
  testing::WriteBytes(dir / "b.png", "not a png");
  WriteDepthPng(dir / "c.png", ConstantDepth(6, 8, 30));
  DepthDirectorySource source(dir.path(), TinyCamera());
  auto frame = source.Next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_TRUE(frame->depth.empty());
  EXPECT_NE(frame->error.find("a.png"), std::string::npos) << frame->error;
  EXPECT_NE(frame->error.find("8x5"), std::string::npos) << frame->error;
  frame = source.Next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_NE(frame->error.find("b.png"), std::string::npos) << frame->error;
  frame = source.Next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_TRUE(frame->error.empty());
  EXPECT_EQ(frame->depth.at<std::uint16_t>(0, 0), 30);
}

TEST(DepthDirectorySource, OneDepthPngIsAStreamOfOneFrame) {
  testing::TempDir dir;
  WriteDepthPng(dir / DatasetFrameFileName(FrameKind::kDepth, 1, 7), ConstantDepth(6, 8, 70), DepthPngEncoding::kNyuPacked);
  WriteDepthPng(dir / "plain.png", ConstantDepth(6, 8, 40));
  DepthDirectorySource nyu(dir / DatasetFrameFileName(FrameKind::kDepth, 1, 7), TinyCamera());
  EXPECT_TRUE(nyu.is_nyu_dataset());
  ASSERT_EQ(nyu.FrameCount(), 1);
  auto frame = nyu.Next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->number, 7);
  EXPECT_EQ(frame->depth.at<std::uint16_t>(0, 0), 70);
  EXPECT_FALSE(nyu.Next().has_value());
  DepthDirectorySource plain(dir / "plain.png", TinyCamera());
  frame = plain.Next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->number, 1);
  EXPECT_EQ(frame->depth.at<std::uint16_t>(0, 0), 40);
  // A file that is not a PNG is neither.
  testing::WriteBytes(dir / "notes.txt", "no frames here");
  try {
    DepthDirectorySource source(dir / "notes.txt", TinyCamera());
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("notes.txt: is neither a folder of depth frames nor a depth PNG"), std::string::npos)
        << error.what();
  }
}

TEST(DepthDirectorySource, NamesTheDirectoryWhenItIsMissingOrEmpty) {
  testing::TempDir dir;
  try {
    DepthDirectorySource source(dir / "missing", TinyCamera());
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("missing"), std::string::npos);
  }
  testing::WriteBytes(dir / "notes.txt", "no frames here");
  EXPECT_THROW(DepthDirectorySource(dir.path(), TinyCamera()), Error);
  WriteDepthPng(dir / "a.png", ConstantDepth(6, 8, 10));
  DepthDirectoryOptions options;
  options.first = 2;
  EXPECT_THROW(DepthDirectorySource(dir.path(), TinyCamera(), options), Error);
}

}  // namespace
}  // namespace handpose
