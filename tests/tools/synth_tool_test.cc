#include <gtest/gtest.h>

#include <fstream>

#include "handpose/core/camera_file.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/nyu_mat_files.h"
#include "handpose/ik/pose_record.h"
#include "handpose/model/pose_file.h"
#include "testing/temp_dir.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

using testing::RunTool;

// synth --example-poses reads a coefficient file or a poses.jsonl; with no spread every frame is
// the example itself, and a file holding no pose is an error naming it.
TEST(SynthTool, ExamplePosesFromACoefficientFileOrPosesJsonl) {
  testing::TempDir dir;
  PoseCoefficients example = PoseCoefficients::Zero();
  example.head<3>() << -60, 40, 780;
  example.segment<3>(coeff::kOrientationX) << 0.3, -0.2, 0.1;
  example[coeff::kThumbTheta] = 0.2;
  WritePoseFile(dir / "examples.txt", {example});
  const std::string exact = " --frames 2 --seed 4 --example-position-spread-mm 0 --example-rotation-spread 0 --example-angle-spread 0";
  const auto from_text = RunTool("synth", "--out " + (dir / "a").string() + " --example-poses " + (dir / "examples.txt").string() + exact);
  ASSERT_EQ(from_text.exit_code, 0) << from_text.stderr_text;
  for (const PoseCoefficients& pose : ReadPoseFile(dir / "a" / "coefficients.txt")) {
    EXPECT_LT((pose - example).cwiseAbs().maxCoeff(), 1e-6) << pose.transpose();
  }

  PoseRecord record;
  record.frame = 1;
  record.coefficients = example;
  record.keypoints.resize(kPoseRecordKeypointCount);
  WritePoseRecords(dir / "examples.jsonl", {record, MissingPoseRecord(2, "no hand")});
  const auto from_jsonl = RunTool("synth", "--out " + (dir / "b").string() + " --example-poses " + (dir / "examples.jsonl").string() + exact);
  ASSERT_EQ(from_jsonl.exit_code, 0) << from_jsonl.stderr_text;
  EXPECT_EQ(ReadPoseFile(dir / "b" / "coefficients.txt"), ReadPoseFile(dir / "a" / "coefficients.txt"));

  WritePoseRecords(dir / "empty.jsonl", {MissingPoseRecord(1, "no hand")});
  const auto empty = RunTool("synth", "--out " + (dir / "c").string() + " --example-poses " + (dir / "empty.jsonl").string());
  EXPECT_NE(empty.exit_code, 0);
  EXPECT_NE(empty.stderr_text.find("empty.jsonl: holds no pose"), std::string::npos) << empty.stderr_text;
}

// synth --camera renders through another camera's intrinsics: its cameras.json says so (depth in mm)
// and the true keypoints project with them.
TEST(SynthTool, RendersThroughAnotherCamera) {
  testing::TempDir dir;
  const auto result = RunTool("synth", "--out " + (dir / "sr305").string() + " --frames 2 --sequence --seed 5 --camera sr305");
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const std::vector<Camera> cameras = ReadCameraRigFile(dir / "sr305" / "cameras.json");
  ASSERT_EQ(cameras.size(), 1u);
  EXPECT_DOUBLE_EQ(cameras[0].intrinsics.fx, Sr305CameraIntrinsics().fx);
  EXPECT_DOUBLE_EQ(cameras[0].intrinsics.cx, Sr305CameraIntrinsics().cx);
  EXPECT_DOUBLE_EQ(cameras[0].intrinsics.depth_unit_mm, 1.0);
  const NyuJointData joints = ReadNyuJointData(dir / "sr305" / "joint_data.mat");
  ASSERT_EQ(joints.joint_uvd.at(0).size(), 2u);
  // Keypoint 0's uvd is its xyz projected by the SR305 intrinsics (NYU's xyz has y up).
  const Eigen::Vector3d xyz = joints.joint_xyz[0][0].row(0).transpose();
  const Eigen::Vector3d uvd = joints.joint_uvd[0][0].row(0).transpose();
  EXPECT_NEAR(uvd.x(), Sr305CameraIntrinsics().cx + Sr305CameraIntrinsics().fx * xyz.x() / xyz.z(), 0.01);
  EXPECT_NEAR(uvd.z(), xyz.z(), 0.01);
  EXPECT_NE(RunTool("synth", "--out " + (dir / "bad").string() + " --frames 1 --camera nowhere.json").exit_code, 0);
}

}  // namespace
}  // namespace handpose
