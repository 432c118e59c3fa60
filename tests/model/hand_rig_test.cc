#include "handpose/core/error.h"
#include "handpose/model/hand_rig.h"

#include <gtest/gtest.h>

#include "handpose/model/hand_model.h"
#include "handpose/model/scale_finger_lengths.h"
#include "testing/libhand_model.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

using testing::LibHandRightModel;

TEST(RotationVectorToMatrix, MatchesEigenAngleAxisAndIsSmoothAtZero) {
  const Eigen::Vector3d omega(0.3, -1.2, 2.0);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
  EXPECT_LT((RotationVectorToMatrix(omega) - expected).norm(), 1e-12);
  EXPECT_LT((RotationVectorToMatrix(Eigen::Vector3d(1e-9, 0, 0)) - Eigen::Matrix3d::Identity()).norm(), 1e-8);
}

TEST(HandRig, RestPoseReproducesTheBindMesh) {
  const HandModel* model = LibHandRightModel();
  if (!model) GTEST_SKIP() << testing::MissingSharedData(testing::kLibHandRightModel);
  // Skinning with the skeleton's own rest transforms gives the rest positions exactly.
  const LinearBlendSkinning skinning(model->mesh());
  std::vector<Eigen::Affine3d> rest;
  model->mesh().skeleton.ForwardKinematics(model->mesh().skeleton.RestLocalTransforms(), Eigen::Affine3d::Identity(), rest);
  std::vector<SkinningMatrix> matrices;
  ComputeSkinningMatrices(model->mesh().skeleton, rest, matrices);
  Eigen::Matrix3Xf skinned;
  skinning.Skin(matrices, skinned);
  EXPECT_LT((skinned - skinning.rest_positions()).cwiseAbs().maxCoeff(), 1e-3f) << "mm";
  // Zero angles through the rig: the rest mesh placed by the base transform and the position.
  PoseCoefficients zero = PoseCoefficients::Zero();
  zero[coeff::kPositionZ] = 700;
  Eigen::Matrix3Xf posed;
  model->PoseMesh(zero, 1.0, posed);
  const Eigen::Matrix3Xf expected =
      (HandRig::Base().cast<float>() * skinning.rest_positions()).colwise() + Eigen::Vector3f(0, 0, 700);
  EXPECT_LT((posed - expected).cwiseAbs().maxCoeff(), 1e-3f);
}

TEST(HandRig, OneCoefficientMovesOnlyItsBoneChain) {
  const HandModel* model = LibHandRightModel();
  if (!model) GTEST_SKIP() << testing::MissingSharedData(testing::kLibHandRightModel);
  const SkinnedMesh& mesh = model->mesh();
  PoseCoefficients rest = PoseCoefficients::Zero();
  rest[coeff::kPositionZ] = 700;
  Eigen::Matrix3Xf before, after;
  model->PoseMesh(rest, 1.0, before);
  for (int coefficient : {coeff::FingerKnuckleEnd(2), coeff::kThumbK1Theta, coeff::kWristPhi, coeff::FingerTwist(3)}) {
    PoseCoefficients moved = rest;
    moved[coefficient] = -0.5;
    model->PoseMesh(moved, 1.0, after);
    const int joint = model->rig().DrivenJoint(coefficient);
    ASSERT_GE(joint, 0);
    int moved_inside = 0;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
      bool in_chain = false;
      for (const BoneInfluence& influence : mesh.influences[static_cast<std::size_t>(v)]) {
        in_chain = in_chain || mesh.skeleton.IsInChain(joint, influence.joint);
      }
      const float displacement = (after.col(v) - before.col(v)).norm();
      if (!in_chain) {
        ASSERT_LT(displacement, 1e-4f) << "vertex " << v << " moved by coefficient " << coefficient;
      } else {
        moved_inside += displacement > 0.1f;
      }
    }
    EXPECT_GT(moved_inside, 10) << "coefficient " << coefficient << " moved nothing";
  }
}

TEST(HandRig, FlexionBendsFingersTowardsThePalm) {
  const HandModel* model = LibHandRightModel();
  if (!model) GTEST_SKIP() << testing::MissingSharedData(testing::kLibHandRightModel);
  PoseCoefficients open = PoseCoefficients::Zero();
  open[coeff::kPositionZ] = 600;
  PoseCoefficients fist = open;
  for (int f = 0; f < coeff::kFingerCount; ++f) {
    fist[coeff::FingerPhi(f)] = -1.2;
    fist[coeff::FingerKnuckleMid(f)] = -1.3;
    fist[coeff::FingerKnuckleEnd(f)] = -1.0;
  }
  PoseCoefficients extended = open;
  extended[coeff::FingerPhi(3)] = 0.6;
  const auto point = [&](const std::vector<Eigen::Vector3d>& points, const char* name) {
    return points[static_cast<std::size_t>(model->FindKeypoint(name))];
  };
  const auto open_points = model->KeypointPositions(open);
  const auto fist_points = model->KeypointPositions(fist);
  const auto extended_points = model->KeypointPositions(extended);
  // At rest the fingers point up (-y).
  EXPECT_LT(point(open_points, "F4_KNU3_A").y(), point(open_points, "PALM_6").y() - 60);
  // Curling the index brings its tip much closer to the palm...
  const double open_distance = (point(open_points, "F4_KNU3_A") - point(open_points, "PALM_6")).norm();
  const double fist_distance = (point(fist_points, "F4_KNU3_A") - point(fist_points, "PALM_6")).norm();
  EXPECT_LT(fist_distance, 0.6 * open_distance);
  // ... on the other side of the palm plane than hyperextension takes it.
  const Eigen::Vector3d palm_normal = (point(open_points, "PALM_1") - point(open_points, "PALM_3"))
                                          .cross(point(open_points, "PALM_2") - point(open_points, "PALM_3"));
  const double flexed_side = (point(fist_points, "F4_KNU3_A") - point(open_points, "PALM_3")).dot(palm_normal);
  const double extended_side = (point(extended_points, "F4_KNU3_A") - point(open_points, "PALM_3")).dot(palm_normal);
  EXPECT_LT(flexed_side * extended_side, 0);
}

TEST(HandRig, RejectsSkeletonsWithoutLibHandJoints) {
  const auto path = testing::SharedDataFile("webxr/generic-hand-right.glb");
  if (!path) GTEST_SKIP() << testing::MissingSharedData("webxr/generic-hand-right.glb");
  EXPECT_THROW(LoadHandModel(*path), Error);
}

}  // namespace
}  // namespace handpose

namespace handpose {
namespace {

TEST(ScaleFingerLengths, LengthensOnlyTheChosenFinger) {
  const HandModel model = LoadHandModel(DefaultHandModelPath());
  PoseCoefficients rest = PoseCoefficients::Zero();
  rest[coeff::kPositionZ] = 500;
  FingerLengths lengths;
  EXPECT_EQ(ScaleFingerLengths(model, lengths).KeypointPositions(rest), model.KeypointPositions(rest));
  lengths.factor[2] = 1.2;  // F2, the middle finger
  const HandModel longer = ScaleFingerLengths(model, lengths);
  const auto a = model.KeypointPositions(rest), b = longer.KeypointPositions(rest);
  const auto at = [&](const std::vector<Eigen::Vector3d>& points, const char* name) {
    return points[static_cast<std::size_t>(model.FindKeypoint(name))];
  };
  const double before = (at(a, "F3_KNU3_A") - at(a, "F3_KNU1_B")).norm();
  const double after = (at(b, "F3_KNU3_A") - at(b, "F3_KNU1_B")).norm();
  EXPECT_GT(after, 1.1 * before);
  EXPECT_LT(after, 1.25 * before);
  EXPECT_EQ(at(a, "F4_KNU3_A"), at(b, "F4_KNU3_A"));
  EXPECT_EQ(at(a, "TH_KNU3_A"), at(b, "TH_KNU3_A"));
  lengths.factor[0] = 3.0;
  EXPECT_THROW(ScaleFingerLengths(model, lengths), Error);
}

}  // namespace
}  // namespace handpose
