#include "handpose/model/fit_keypoints.h"

#include <gtest/gtest.h>

#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"
#include "handpose/core/joints_text.h"
#include "handpose/model/fit_keypoint_sequence.h"
#include "handpose/model/nyu_keypoint_targets.h"
#include "testing/libhand_model.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

using testing::MissingSharedData;
using testing::SharedDataFile;

const char* kLabels = "nyu/nyu_test_groundtruth_label_0001-2000.txt";

std::vector<std::vector<KeypointTarget>> NyuSequence(const HandModel& model, int frames, int stride) {
  const JointFrames labels = ReadJointsText(*SharedDataFile(kLabels));
  std::vector<std::vector<KeypointTarget>> sequence;
  for (int f = 0; f < frames; ++f) {
    sequence.push_back(NyuEvaluationTargets(model, labels[static_cast<std::size_t>(f * stride)], NyuCameraIntrinsics()));
  }
  return sequence;
}

TEST(FitKeypoints, RecoversAKnownPoseOfTheModel) {
  const HandModel* model = testing::LibHandRightModel();
  if (!model) GTEST_SKIP() << MissingSharedData(testing::kLibHandRightModel);
  PoseCoefficients truth = PoseCoefficients::Zero();
  truth.segment<3>(coeff::kPositionX) << 20, -10, 650;
  truth.segment<3>(coeff::kOrientationX) << 0.2, -0.3, 0.1;
  truth[coeff::FingerPhi(1)] = -0.6;
  truth[coeff::FingerKnuckleMid(2)] = -0.8;
  truth[coeff::kThumbK1Phi] = -0.4;
  std::vector<KeypointTarget> targets;
  const auto positions = model->KeypointPositions(truth, 1.05);
  for (std::size_t k = 0; k < positions.size(); ++k) targets.push_back({static_cast<int>(k), positions[k]});
  KeypointFitOptions options;
  options.fit_scale = true;
  const KeypointFit fit = FitKeypoints(*model, targets, std::nullopt, options);
  EXPECT_LT(fit.mean_error_mm, 0.05);
  EXPECT_NEAR(fit.scale, 1.05, 1e-3);
}

// The real-data check of the hand model issue: the LibHand model's kinematics reproduce the NYU labels.
TEST(FitKeypoints, LibHandKinematicsReproduceNyuLabels) {
  const HandModel* model = testing::LibHandRightModel();
  if (!model || !SharedDataFile(kLabels)) GTEST_SKIP() << MissingSharedData(kLabels);
  const auto sequence = NyuSequence(*model, 40, 50);
  KeypointSequenceFitOptions options;
  options.scale_sample_frames = 20;
  const KeypointSequenceFit full = FitKeypointSequence(*model, sequence, options);
  EXPECT_LT(full.mean_error_mm, 2.0);
  EXPECT_NEAR(full.scale, 1.03, 0.03);
  options.frame.reduced = true;
  const KeypointSequenceFit reduced = FitKeypointSequence(*model, sequence, options);
  EXPECT_LT(reduced.mean_error_mm, 4.0);
  EXPECT_GT(reduced.mean_error_mm, full.mean_error_mm);
}

// The check can fail: the mirror-image (left) hand does not fit the NYU labels.
TEST(FitKeypoints, TheLeftHandDoesNotFitNyuLabels) {
  const auto left = SharedDataFile(testing::kLibHandLeftModel);
  if (!left || !SharedDataFile(kLabels)) GTEST_SKIP() << MissingSharedData(testing::kLibHandLeftModel);
  const HandModel model = LoadHandModel(*left);
  KeypointSequenceFitOptions options;
  options.scale_sample_frames = 10;
  EXPECT_GT(FitKeypointSequence(model, NyuSequence(model, 10, 100), options).mean_error_mm, 5.0);
}

TEST(FitKeypointSequence, ResultDoesNotDependOnTheThreadCount) {
  const HandModel* model = testing::LibHandRightModel();
  if (!model || !SharedDataFile(kLabels)) GTEST_SKIP() << MissingSharedData(kLabels);
  const auto sequence = NyuSequence(*model, 12, 1);
  KeypointSequenceFitOptions options;
  options.block_frames = 4;
  options.scale_sample_frames = 4;
  options.parallel.num_threads = 1;
  const KeypointSequenceFit one = FitKeypointSequence(*model, sequence, options);
  options.parallel.num_threads = 3;
  const KeypointSequenceFit three = FitKeypointSequence(*model, sequence, options);
  EXPECT_EQ(one.scale, three.scale);
  for (std::size_t f = 0; f < sequence.size(); ++f) EXPECT_EQ(one.frames[f].coefficients, three.frames[f].coefficients);
}

TEST(FitKeypoints, RejectsBadTargets) {
  const HandModel* model = testing::LibHandRightModel();
  if (!model) GTEST_SKIP() << MissingSharedData(testing::kLibHandRightModel);
  EXPECT_THROW(FitKeypoints(*model, {}, std::nullopt), Error);
  EXPECT_THROW(FitKeypoints(*model, {{99, Eigen::Vector3d::Zero()}}, std::nullopt), Error);
  std::vector<KeypointTarget> nan_target(3, {0, Eigen::Vector3d(std::nan(""), 0, 0)});
  EXPECT_THROW(FitKeypoints(*model, nan_target, std::nullopt), Error);
}

}  // namespace
}  // namespace handpose
