#include "handpose/model/generate_default_hand.h"

#include <gtest/gtest.h>

#include "handpose/core/camera_presets.h"
#include "handpose/core/joints_text.h"
#include "handpose/core/random.h"
#include "handpose/model/decimate_skinned_mesh.h"
#include "handpose/model/fit_keypoint_sequence.h"
#include "handpose/model/hand_model_file.h"
#include "handpose/model/nyu_keypoint_targets.h"
#include "testing/libhand_model.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

PoseCoefficients RandomPose(Rng& rng) {
  PoseCoefficients pose = PoseCoefficients::Zero();
  pose.segment<3>(coeff::kPositionX) << rng.Uniform(-100, 100), rng.Uniform(-100, 100), rng.Uniform(400, 900);
  pose.segment<3>(coeff::kOrientationX) << rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1);
  for (int i = coeff::kWristTheta; i < kPoseCoefficientCount; ++i) {
    const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(i)];
    pose[i] = rng.Uniform(info.lower, info.upper);
  }
  return pose;
}

TEST(DefaultHand, HasLibHandsSkeletonKeypointsAndThePapersFaceCount) {
  const HandModel& model = testing::DefaultHandModel();
  const SkinnedMesh& mesh = model.mesh();
  // A closed triangle mesh has an even number of faces (F = 2V - 4 for a sphere), so the paper's 3,381
  // (LibHand's count, one face a quad) is met to within one.
  EXPECT_NEAR(mesh.triangle_count(), 3381, 1);
  EXPECT_GT(mesh.vertex_count(), 1500);
  EXPECT_LT(mesh.vertex_count(), 1900);
  EXPECT_EQ(mesh.skeleton.size(), 22);
  EXPECT_LE(mesh.MaxInfluences(), 4);
  EXPECT_GE(mesh.MaxInfluences(), 2) << "joints blend between bones";
  EXPECT_EQ(model.keypoints().size(), 36u);
  mesh.Check("default hand");
  // A closed surface: no boundary edges (a coarser grid than the default leaves a few where two sheets
  // of skin pass through one cell between fingers).
  int boundary = 0;
  for (const auto edge : mesh.mesh.edges()) boundary += mesh.mesh.is_boundary(edge);
  EXPECT_EQ(boundary, 0);
}

TEST(DefaultHand, TheShippedFileIsWhatTheGeneratorMakes) {
  const HandModel generated = GenerateDefaultHand();
  const HandModel& shipped = testing::DefaultHandModel();
  ASSERT_EQ(generated.mesh().vertex_count(), shipped.mesh().vertex_count()) << "rerun make-hand-model --out data/default_hand.hand";
  EXPECT_EQ(RestPositions(generated.mesh()), RestPositions(shipped.mesh()));
  EXPECT_EQ(Triangles(generated.mesh()), Triangles(shipped.mesh()));
}

TEST(DefaultHand, AcceptsTheSameCoefficientsAsLibHand) {
  const HandModel* libhand = testing::LibHandRightModel();
  if (!libhand) GTEST_SKIP() << testing::MissingSharedData(testing::kLibHandRightModel);
  const HandModel& model = testing::DefaultHandModel();
  Rng rng(2014);
  for (int trial = 0; trial < 20; ++trial) {
    const PoseCoefficients pose = RandomPose(rng);
    const auto ours = model.KeypointPositions(pose), theirs = libhand->KeypointPositions(pose);
    for (std::size_t k = 0; k < ours.size(); ++k) ASSERT_LT((ours[k] - theirs[k]).norm(), 0.5) << model.keypoints()[k].name;
  }
  // The surfaces agree to within a few millimetres on average, posed alike.
  const PoseCoefficients pose = RandomPose(rng);
  Eigen::Matrix3Xf ours, theirs;
  model.PoseMesh(pose, 1.0, ours);
  libhand->PoseMesh(pose, 1.0, theirs);
  const std::vector<float> distances = PointToMeshDistances(ours, theirs, Triangles(libhand->mesh()));
  double mean = 0;
  for (float d : distances) mean += d;
  mean /= static_cast<double>(distances.size());
  EXPECT_LT(mean, 10.0);
  EXPECT_GT(mean, 0.5) << "the mesh is the project's own, not LibHand's";
}

TEST(DefaultHand, FitsNyuLabelsLikeLibHand) {
  const char* labels_name = "nyu/nyu_test_groundtruth_label_0001-2000.txt";
  const auto labels_path = testing::SharedDataFile(labels_name);
  if (!labels_path) GTEST_SKIP() << testing::MissingSharedData(labels_name);
  const HandModel& model = testing::DefaultHandModel();
  const JointFrames labels = ReadJointsText(*labels_path);
  std::vector<std::vector<KeypointTarget>> sequence;
  for (int f = 0; f < 20; ++f) sequence.push_back(NyuEvaluationTargets(model, labels[static_cast<std::size_t>(f * 97)], NyuCameraIntrinsics()));
  KeypointSequenceFitOptions options;
  options.scale_sample_frames = 10;
  EXPECT_LT(FitKeypointSequence(model, sequence, options).mean_error_mm, 2.0);
}

}  // namespace
}  // namespace handpose
