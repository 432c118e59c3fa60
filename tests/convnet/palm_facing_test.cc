#include "handpose/convnet/palm_facing.h"

#include <gtest/gtest.h>

#include <cmath>

#include "handpose/core/error.h"
#include "handpose/model/pose_coefficients.h"
#include "testing/libhand_model.h"

namespace handpose {
namespace {

// The default hand at 600 mm, turned by a rotation vector; its keypoints and their names.
double FacingOfTheDefaultHand(const Eigen::Vector3d& rotation) {
  const HandModel& model = testing::DefaultHandModel();
  PoseCoefficients pose = PoseCoefficients::Zero();
  pose.segment<3>(coeff::kPositionX) << 0, 0, 600;
  pose.segment<3>(coeff::kOrientationX) = rotation;
  std::vector<std::string> names;
  for (const Keypoint& keypoint : model.keypoints()) names.push_back(keypoint.name);
  const std::optional<double> facing = PalmFacing(names, model.KeypointPositions(pose));
  EXPECT_TRUE(facing.has_value());
  return facing.value_or(0);
}

// synth's rest orientation shows the palm (pose_generator.h); half a turn about the vertical axis
// shows the back, a quarter turn the edge.
TEST(PalmFacing, ThePalmFacesTheCameraAtRestAndTheBackAfterHalfATurn) {
  EXPECT_GT(FacingOfTheDefaultHand(Eigen::Vector3d::Zero()), 0.8);
  EXPECT_LT(FacingOfTheDefaultHand(Eigen::Vector3d(0, M_PI, 0)), -0.8);
  EXPECT_LT(std::abs(FacingOfTheDefaultHand(Eigen::Vector3d(0, M_PI / 2, 0))), 0.4);
}

TEST(PalmFacing, NeedsTheThreePalmKeypoints) {
  const std::vector<std::string> names = {"PALM_1", "PALM_2", "F1_KNU3_A"};
  const std::vector<Eigen::Vector3d> xyz = {{0, 0, 500}, {10, 0, 500}, {0, 10, 500}};
  EXPECT_FALSE(PalmFacing(names, xyz).has_value());
  const std::vector<Eigen::Vector3d> collinear = {{0, 0, 500}, {10, 0, 500}, {20, 0, 500}};
  EXPECT_FALSE(PalmFacing({"PALM_1", "PALM_2", "PALM_3"}, collinear).has_value());
  EXPECT_THROW(PalmFacing(names, {{0, 0, 500}}), Error);
}

}  // namespace
}  // namespace handpose
