#include "handpose/model/mirror_hand_model.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "handpose/core/error.h"
#include "handpose/model/hand_model_file.h"
#include "handpose/model/mirror_pose_coefficients.h"
#include "testing/error_of.h"
#include "testing/libhand_model.h"

namespace handpose {
namespace {

using testing::DefaultHandModel;

PoseCoefficients SomePose() {
  PoseCoefficients pose = PoseCoefficients::Zero();
  pose[coeff::kPositionX] = -80;
  pose[coeff::kPositionY] = 35;
  pose[coeff::kPositionZ] = 650;
  pose[coeff::kOrientationX] = 0.4;
  pose[coeff::kOrientationY] = -0.9;
  pose[coeff::kOrientationZ] = 0.6;
  pose[coeff::kWristPhi] = 0.2;
  pose[coeff::kThumbTheta] = 0.3;
  pose[coeff::FingerPhi(1)] = -0.7;
  pose[coeff::FingerKnuckleMid(2)] = -0.5;
  pose[coeff::FingerTwist(3)] = 0.1;
  return pose;
}

Eigen::Vector3d Mirrored(const Eigen::Vector3d& point) { return {-point.x(), point.y(), point.z()}; }

TEST(MirrorPoseCoefficients, FlipsTheGlobalPartAndIsItsOwnInverse) {
  const PoseCoefficients pose = SomePose();
  const PoseCoefficients mirrored = MirrorPoseCoefficients(pose);
  EXPECT_EQ(mirrored[coeff::kPositionX], 80);
  EXPECT_EQ(mirrored[coeff::kPositionY], 35);
  EXPECT_EQ(mirrored[coeff::kOrientationX], 0.4);
  EXPECT_EQ(mirrored[coeff::kOrientationY], 0.9);
  EXPECT_EQ(mirrored[coeff::kOrientationZ], -0.6);
  EXPECT_EQ(mirrored.tail<36>(), pose.tail<36>());
  EXPECT_EQ(MirrorPoseCoefficients(mirrored), pose);
}

TEST(MirrorHandModel, TheLeftHandIsTheMirrorImageOfTheRight) {
  const HandModel& right = DefaultHandModel();
  ASSERT_EQ(right.side(), HandSide::kRight);
  const HandModel left = MirrorHandModel(right);
  EXPECT_EQ(left.side(), HandSide::kLeft);
  const PoseCoefficients pose = SomePose();
  const double scale = 1.07;
  // Keypoints: the left hand at the mirrored pose lands on the right's keypoints, mirrored.
  const std::vector<Eigen::Vector3d> a = right.KeypointPositions(pose, scale);
  const std::vector<Eigen::Vector3d> b = left.KeypointPositions(MirrorPoseCoefficients(pose), scale);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_LT((Mirrored(a[k]) - b[k]).norm(), 1e-9) << right.keypoints()[k].name;
  // The mesh too.
  Eigen::Matrix3Xf right_mesh, left_mesh;
  right.PoseMesh(pose, scale, right_mesh);
  left.PoseMesh(MirrorPoseCoefficients(pose), scale, left_mesh);
  right_mesh.row(0) *= -1;
  EXPECT_LT((right_mesh - left_mesh).cwiseAbs().maxCoeff(), 1e-3f) << "mm";
  // At the same pose the two hands are not mirror images: the thumb is on the other side of the palm.
  const std::vector<Eigen::Vector3d> c = left.KeypointPositions(pose, scale);
  const int thumb = right.FindKeypoint("TH_KNU3_A");
  const int palm = right.FindKeypoint("PALM_3");
  ASSERT_GE(thumb, 0);
  ASSERT_GE(palm, 0);
  EXPECT_LT((a[thumb] - a[palm]).dot(c[thumb] - c[palm]) / (a[thumb] - a[palm]).squaredNorm(), 0.9);
}

TEST(MirrorHandModel, MirroringTwiceGivesTheRightHandBack) {
  const HandModel& right = DefaultHandModel();
  const HandModel again = MirrorHandModel(MirrorHandModel(right));
  EXPECT_EQ(again.side(), HandSide::kRight);
  const PoseCoefficients pose = SomePose();
  const std::vector<Eigen::Vector3d> a = right.KeypointPositions(pose);
  const std::vector<Eigen::Vector3d> b = again.KeypointPositions(pose);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_LT((a[k] - b[k]).norm(), 1e-12);
  EXPECT_EQ(HandModelForSide(right, HandSide::kRight).side(), HandSide::kRight);
  EXPECT_EQ(HandModelForSide(right, HandSide::kLeft).side(), HandSide::kLeft);
  // Model files hold right hands, so a left one is not written as if it were one.
  EXPECT_EQ(testing::ErrorOf([&] { WriteHandModelFile("left.hand", MirrorHandModel(right)); }),
            "left.hand: a hand model file holds a right hand; a left hand is its mirror image (MirrorHandModel)");
  EXPECT_FALSE(std::filesystem::exists("left.hand"));
}

TEST(HandSide, NamesAndParsesBothSidesAndRejectsOthers) {
  EXPECT_STREQ(HandSideName(HandSide::kRight), "right");
  EXPECT_STREQ(HandSideName(HandSide::kLeft), "left");
  EXPECT_EQ(ParseHandSide("left", "x"), HandSide::kLeft);
  EXPECT_EQ(ParseHandSide("right", "x"), HandSide::kRight);
  EXPECT_EQ(OtherHandSide(HandSide::kLeft), HandSide::kRight);
  EXPECT_EQ(testing::ErrorOf([] { ParseHandSide("Left", "poses.jsonl line 3"); }),
            "poses.jsonl line 3: hand side 'Left' is neither 'right' nor 'left'");
}

}  // namespace
}  // namespace handpose
