#include "handpose/model/libhand_pose.h"

#include <gtest/gtest.h>

#include "handpose/core/error.h"
#include "handpose/model/hand_model.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

PoseCoefficients Placed() {
  PoseCoefficients base = PoseCoefficients::Zero();
  base[coeff::kPositionZ] = 500;
  return base;
}

double TipToPalm(const HandModel& model, const PoseCoefficients& pose, const char* tip) {
  const auto points = model.KeypointPositions(pose);
  return (points[static_cast<std::size_t>(model.FindKeypoint(tip))] - points[static_cast<std::size_t>(model.FindKeypoint("PALM_5"))]).norm();
}

TEST(LibHandPose, ReadsEveryNamedPose) {
  for (const char* name : {"a_ok", "fist", "pointing_finger", "relaxed", "rock_on", "stop_it", "thumbs_up", "vulcan_salute"}) {
    const std::string relative = std::string("libhand/poses/") + name + ".yml";
    const auto path = testing::SharedDataFile(relative);
    if (!path) GTEST_SKIP() << testing::MissingSharedData(relative);
    const LibHandPose pose = ReadLibHandPose(*path);
    EXPECT_GE(pose.joints.size(), 15u) << name;
    EXPECT_NEAR(std::abs(pose.rotation.determinant()), 1.0, 1e-3) << name;
  }
}

TEST(LibHandPose, FistCurlsTheFingersAndPointingKeepsTheIndexOut) {
  const auto fist_path = testing::SharedDataFile("libhand/poses/fist.yml");
  const auto pointing_path = testing::SharedDataFile("libhand/poses/pointing_finger.yml");
  if (!fist_path || !pointing_path) GTEST_SKIP() << testing::MissingSharedData("libhand/poses/fist.yml");
  const HandModel model = LoadHandModel(DefaultHandModelPath());
  const LibHandPoseCoefficients fist = LibHandPoseToCoefficients(ReadLibHandPose(*fist_path), Placed());
  EXPECT_TRUE(fist.dropped.empty());
  EXPECT_DOUBLE_EQ(fist.coefficients[coeff::FingerKnuckleMid(0)], -1.6580628156661987);
  const LibHandPoseCoefficients pointing = LibHandPoseToCoefficients(ReadLibHandPose(*pointing_path), Placed());
  for (const char* tip : {"F1_KNU3_A", "F2_KNU3_A", "F3_KNU3_A", "F4_KNU3_A"}) {
    EXPECT_LT(TipToPalm(model, fist.coefficients, tip), 0.7 * TipToPalm(model, Placed(), tip)) << tip;
  }
  // The index (F4) points; the middle finger curls.
  EXPECT_GT(TipToPalm(model, pointing.coefficients, "F4_KNU3_A"), 0.85 * TipToPalm(model, Placed(), "F4_KNU3_A"));
  EXPECT_LT(TipToPalm(model, pointing.coefficients, "F3_KNU3_A"), 0.7 * TipToPalm(model, Placed(), "F3_KNU3_A"));
}

TEST(LibHandPose, ReportsAnglesNoCoefficientHolds) {
  const auto path = testing::SharedDataFile("libhand/poses/a_ok.yml");
  if (!path) GTEST_SKIP() << testing::MissingSharedData("libhand/poses/a_ok.yml");
  const LibHandPoseCoefficients ok = LibHandPoseToCoefficients(ReadLibHandPose(*path), Placed());
  bool metacarpals = false;
  for (const DroppedAngle& dropped : ok.dropped) metacarpals = metacarpals || dropped.joint == "metacarpals";
  EXPECT_TRUE(metacarpals) << "a_ok turns the palm, which the coefficients leave to the orientation";
}

TEST(LibHandPose, BadFilesNameTheFileAndJoint) {
  testing::TempDir dir;
  testing::WriteBytes(dir / "thumb.yml", "%YAML:1.0\nhand_joints:\n   finger6joint1: [ 0.1, 0., 0. ]\n");
  try {
    ReadLibHandPose(dir / "thumb.yml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown joint 'finger6joint1'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("thumb.yml"), std::string::npos) << e.what();
  }
  testing::WriteBytes(dir / "short.yml", "%YAML:1.0\nhand_joints:\n   finger1joint1: [ 0.1, 0. ]\n");
  EXPECT_THROW(ReadLibHandPose(dir / "short.yml"), Error);
  testing::WriteBytes(dir / "none.yml", "%YAML:1.0\nrotation: [ 1, 0, 0, 0, 1, 0, 0, 0, 1 ]\n");
  EXPECT_THROW(ReadLibHandPose(dir / "none.yml"), Error);
  testing::WriteBytes(dir / "scaled.yml", "%YAML:1.0\nrotation: [ 2, 0, 0, 0, 1, 0, 0, 0, 1 ]\nhand_joints:\n   finger1joint1: [ 0.1, 0., 0. ]\n");
  try {
    ReadLibHandPose(dir / "scaled.yml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scaled.yml: 'rotation' is not a rotation matrix"), std::string::npos) << e.what();
  }
  testing::WriteBytes(dir / "garbage.yml", "\x01\x02 not yaml {{{");
  EXPECT_THROW(ReadLibHandPose(dir / "garbage.yml"), Error);
  EXPECT_THROW(ReadLibHandPose(dir / "missing.yml"), Error);
}

}  // namespace
}  // namespace handpose
