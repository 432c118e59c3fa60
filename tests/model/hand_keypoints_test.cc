#include "handpose/model/hand_keypoints.h"

#include <gtest/gtest.h>

#include "handpose/core/error.h"
#include "handpose/core/nyu_joints.h"
#include "handpose/model/hand_model.h"
#include "testing/libhand_model.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

using testing::LibHandRightModel;

TEST(HandKeypoints, EmbeddedDefinitionsEqualTheSharedCsv) {
  const auto path = testing::SharedDataFile("libhand/nyu_keypoints.csv");
  if (!path) GTEST_SKIP() << testing::MissingSharedData("libhand/nyu_keypoints.csv");
  const std::vector<KeypointDefinition> file = ReadKeypointDefinitions(*path);
  const std::vector<KeypointDefinition>& embedded = NyuKeypointDefinitions();
  ASSERT_EQ(file.size(), embedded.size());
  for (std::size_t k = 0; k < file.size(); ++k) {
    EXPECT_EQ(file[k].name, embedded[k].name);
    EXPECT_EQ(file[k].name, NyuJointNames()[k]) << "dataset order";
    EXPECT_EQ(file[k].group, embedded[k].group);
    EXPECT_EQ(file[k].bone, embedded[k].bone);
    EXPECT_EQ(file[k].offset, embedded[k].offset) << file[k].name;
    EXPECT_EQ(file[k].radius, embedded[k].radius) << file[k].name;
  }
}

TEST(HandKeypoints, RestPositionsAreBoneHeadPlusOffsetInMillimetres) {
  const HandModel* model = LibHandRightModel();
  if (!model) GTEST_SKIP() << testing::MissingSharedData(testing::kLibHandRightModel);
  std::vector<Eigen::Affine3d> rest;
  model->mesh().skeleton.ForwardKinematics(model->mesh().skeleton.RestLocalTransforms(), Eigen::Affine3d::Identity(), rest);
  const Eigen::Affine3d model_to_source = model->source().source_to_model.inverse();
  for (std::size_t k = 0; k < model->keypoints().size(); ++k) {
    const Keypoint& keypoint = model->keypoints()[k];
    const KeypointDefinition& definition = NyuKeypointDefinitions()[k];
    const Eigen::Affine3d& bone = rest[static_cast<std::size_t>(keypoint.joint)];
    // In the file's raw mesh space: position - head = offset x 58 mm.
    const Eigen::Vector3d position_raw = model_to_source * (bone * keypoint.local);
    const Eigen::Vector3d head_raw = model_to_source * bone.translation();
    EXPECT_LT((position_raw - head_raw - definition.offset * kLibHandMillimetresPerUnit).norm(), 1e-9) << keypoint.name;
    EXPECT_DOUBLE_EQ(keypoint.radius_mm, definition.radius * kLibHandMillimetresPerUnit);
  }
  // The palm is 0.61 model units wide: 35.4 mm (NYU labels: median 35.3 mm).
  const auto rest_points = model->KeypointPositions(PoseCoefficients::Zero());
  const double palm = (rest_points[static_cast<std::size_t>(model->FindKeypoint("PALM_1"))] -
                       rest_points[static_cast<std::size_t>(model->FindKeypoint("PALM_2"))]).norm();
  EXPECT_NEAR(palm, 0.61 * 58, 0.01);
}

TEST(HandKeypoints, FingertipKeypointsLieAtTheMeshsFingertips) {
  const HandModel* model = LibHandRightModel();
  if (!model) GTEST_SKIP() << testing::MissingSharedData(testing::kLibHandRightModel);
  const Eigen::Matrix3Xf vertices = RestPositions(model->mesh());
  const auto rest_points = model->KeypointPositions(PoseCoefficients::Zero());
  const Eigen::Matrix3d base_inverse = HandRig::Base().inverse();
  for (const char* name : {"F1_KNU3_A", "F2_KNU3_A", "F3_KNU3_A", "F4_KNU3_A", "TH_KNU3_A"}) {
    const int k = model->FindKeypoint(name);
    const Eigen::Vector3f tip = (base_inverse * rest_points[static_cast<std::size_t>(k)]).cast<float>();
    const float nearest = (vertices.colwise() - tip).colwise().norm().minCoeff();
    // The sphere centre sits inside the fingertip: the nearest mesh vertex is about a radius away
    // (vertices are ~3 mm apart at the tips).
    EXPECT_LT(nearest, 1.5 * model->keypoints()[static_cast<std::size_t>(k)].radius_mm) << name;
    EXPECT_GT(nearest, 0.5 * model->keypoints()[static_cast<std::size_t>(k)].radius_mm) << name;
  }
}

TEST(HandKeypoints, BadDefinitionFilesNameTheLine) {
  testing::TempDir dir;
  testing::WriteBytes(dir / "k.csv", "index,name,group,bone,offset_x,offset_y,offset_z,radius\n0,A,F1,finger1joint3,1,2,x,0.1\n");
  try {
    ReadKeypointDefinitions(dir / "k.csv");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
  testing::WriteBytes(dir / "short.csv", "index,name\n0,A,F1\n");
  EXPECT_THROW(ReadKeypointDefinitions(dir / "short.csv"), Error);
  const HandModel* model = LibHandRightModel();
  if (!model) return;
  std::vector<KeypointDefinition> unknown_bone = {{"X", "F1", "finger9joint1", Eigen::Vector3d::Zero(), 0.1}};
  const auto path = testing::SharedDataFile(testing::kLibHandRightModel);
  EXPECT_THROW(PlaceKeypoints(LoadSkinnedMesh(*path, {kLibHandMillimetresPerUnit}), unknown_bone), Error);
}

TEST(Interpenetration, ZeroWithoutOverlapLinearInItAndBlindWithinAGroup) {
  const std::vector<Keypoint> spheres = {{"a", "F1", 0, Eigen::Vector3d::Zero(), 5},
                                         {"b", "F2", 0, Eigen::Vector3d::Zero(), 3},
                                         {"c", "F1", 0, Eigen::Vector3d::Zero(), 4}};
  const auto penalty = [&](double distance) {
    // b moves along x towards a; c sits far away, beside a in the same group.
    return SphereOverlapPenalty(spheres, {Eigen::Vector3d::Zero(), Eigen::Vector3d(distance, 0, 0), Eigen::Vector3d(0, 0, 100)});
  };
  EXPECT_EQ(penalty(8.5), 0.0);
  EXPECT_EQ(penalty(8.0), 0.0);
  EXPECT_NEAR(penalty(7.0), 1.0, 1e-12);
  EXPECT_NEAR(penalty(5.0), 3.0, 1e-12);
  EXPECT_NEAR(SphereOverlapPenalty(spheres, {Eigen::Vector3d::Zero(), Eigen::Vector3d(7, 0, 0), Eigen::Vector3d(0, 0, 100)}, 2.0),
              9.0, 1e-12) << "radii scale with the per-user scale";
  // Same group: overlapping a and c costs nothing.
  EXPECT_EQ(SphereOverlapPenalty(spheres, {Eigen::Vector3d::Zero(), Eigen::Vector3d(50, 0, 0), Eigen::Vector3d(1, 0, 0)}), 0.0);
}

TEST(Interpenetration, MeasureNamesTheWorstPair) {
  const std::vector<Keypoint> spheres = {{"a", "F1", 0, Eigen::Vector3d::Zero(), 5},
                                         {"b", "F2", 0, Eigen::Vector3d::Zero(), 3},
                                         {"c", "TH", 0, Eigen::Vector3d::Zero(), 4}};
  // a-b overlap by 1 mm, a-c by 4 mm, b-c (17 mm apart, radii 7) not at all.
  const std::vector<Eigen::Vector3d> centres = {Eigen::Vector3d::Zero(), Eigen::Vector3d(7, 0, 0), Eigen::Vector3d(-5, 0, 0)};
  const SphereOverlap overlap = MeasureSphereOverlap(spheres, centres);
  EXPECT_NEAR(overlap.total_mm, 5.0, 1e-12);
  EXPECT_NEAR(overlap.worst_mm, 4.0, 1e-12);
  EXPECT_EQ(overlap.worst_first, 0u);
  EXPECT_EQ(overlap.worst_second, 2u);
  EXPECT_EQ(overlap.total_mm, SphereOverlapPenalty(spheres, centres));
  const SphereOverlap none = MeasureSphereOverlap(spheres, {Eigen::Vector3d::Zero(), Eigen::Vector3d(50, 0, 0), Eigen::Vector3d(0, 50, 0)});
  EXPECT_EQ(none.total_mm, 0.0);
  EXPECT_EQ(none.worst_mm, 0.0);
}

TEST(Interpenetration, PushingTheIndexIntoItsNeighbourRaisesP) {
  const HandModel* model = LibHandRightModel();
  if (!model) GTEST_SKIP() << testing::MissingSharedData(testing::kLibHandRightModel);
  PoseCoefficients spread = PoseCoefficients::Zero();
  spread[coeff::kPositionZ] = 600;
  for (int f = 0; f < coeff::kFingerCount; ++f) spread[coeff::FingerTheta(f)] = 0.25 * (f - 1.5);
  EXPECT_EQ(model->InterpenetrationPenalty(spread), 0.0) << "spread fingers do not touch";
  double previous = 0;
  for (double theta : {0.0, -0.2, -0.4}) {
    PoseCoefficients pushed = spread;
    pushed[coeff::FingerTheta(3)] = theta;
    const double penalty = model->InterpenetrationPenalty(pushed);
    EXPECT_GE(penalty, previous) << theta;
    previous = penalty;
  }
  EXPECT_GT(previous, 5.0);
}

}  // namespace
}  // namespace handpose
