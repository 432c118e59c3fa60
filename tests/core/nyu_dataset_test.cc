#include "handpose/core/nyu_dataset.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "handpose/core/camera_presets.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/nyu_joints.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

using testing::TempDir;

TEST(DatasetLayout, UsesNyuFileNames) {
  EXPECT_EQ(DatasetFrameFileName(FrameKind::kDepth, 1, 1), "depth_1_0000001.png");
  EXPECT_EQ(DatasetFrameFileName(FrameKind::kSynthDepth, 3, 72757), "synthdepth_3_0072757.png");
  EXPECT_EQ(DatasetFrameFileName(FrameKind::kRgb, 2, 10), "rgb_2_0000010.png");
  EXPECT_EQ(DatasetFrameFileName(FrameKind::kMask, 1, 3), "mask_1_0000003.png");
  EXPECT_THROW(DatasetFrameFileName(FrameKind::kRgb, 0, 10), Error);
}

TEST(NyuDataset, ScansFramesCamerasAndJoints) {
  TempDir dir;
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  cv::Mat depth(camera.height, camera.width, CV_16UC1, cv::Scalar(0));
  depth(cv::Rect(300, 200, 40, 30)).setTo(812);
  for (int frame : {3, 1, 2}) {
    for (int cam = 1; cam <= 2; ++cam) {
      WriteDepthPng(dir / DatasetFrameFileName(FrameKind::kDepth, cam, frame), depth, DepthPngEncoding::kNyuPacked);
    }
  }
  testing::WriteBytes(dir / "depth_1_notaframe.png", "x");
  NyuJointData joints;
  joints.joint_names = NyuJointNames();
  joints.joint_uvd = {JointFrames(3, JointFrame::Constant(kNyuJointCount, 3, 5.0)),
                      JointFrames(3, JointFrame::Constant(kNyuJointCount, 3, 6.0))};
  joints.joint_xyz = joints.joint_uvd;
  WriteNyuJointData(dir / "joint_data.mat", joints);

  const NyuDataset dataset(dir.path(), camera);
  EXPECT_EQ(dataset.camera_count(), 2);
  EXPECT_EQ(dataset.frames(), (std::vector<int>{1, 2, 3}));
  ASSERT_TRUE(dataset.has_joints());
  EXPECT_EQ(dataset.joints().joint_uvd[1][2](0, 0), 6.0);
  const cv::Mat read = dataset.ReadDepth(2, 3);
  EXPECT_EQ(read.at<std::uint16_t>(210, 310), 812);
  EXPECT_EQ(cv::countNonZero(read), 40 * 30);
  EXPECT_THROW(dataset.ReadDepth(1, 4), Error);
  EXPECT_THROW(dataset.ReadRgb(1, 1), Error);
}

TEST(NyuDataset, MissingOrEmptyFoldersAreErrors) {
  TempDir dir;
  EXPECT_THROW(NyuDataset(dir / "nope", NyuCameraIntrinsics()), Error);
  EXPECT_THROW(NyuDataset(dir.path(), NyuCameraIntrinsics()), Error);
}

TEST(NyuDataset, ReadsTheSharedNyuFrame) {
  const auto path = testing::SharedDataFile("nyu/depth_1_0000001.png");
  if (!path) GTEST_SKIP() << testing::MissingSharedData("nyu/depth_1_0000001.png");
  const NyuDataset dataset(path->parent_path(), NyuCameraIntrinsics());
  EXPECT_EQ(dataset.frames(), std::vector<int>{1});
  EXPECT_FALSE(dataset.has_joints());
  EXPECT_EQ(dataset.ReadRgb(1, 1).size(), cv::Size(640, 480));
}

TEST(FrameList, ReadsThePublishedList) {
  const auto path = testing::SharedDataFile("nyu/nyu_test_list_0001-2000.txt");
  if (!path) GTEST_SKIP() << testing::MissingSharedData("nyu/nyu_test_list_0001-2000.txt");
  const std::vector<std::string> frames = ReadFrameList(*path);
  ASSERT_EQ(frames.size(), 2000u);
  EXPECT_EQ(frames.front(), "test/depth_1_0000001.png");
}

}  // namespace
}  // namespace handpose
