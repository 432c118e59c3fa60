#include "handpose/eval/joint_errors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"
#include "handpose/eval/load_joint_file.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

using testing::MissingSharedData;
using testing::SharedDataFile;

JointFrames Frames(int count, int joints, double depth) {
  return JointFrames(static_cast<std::size_t>(count), JointFrame::Constant(joints, 3, depth));
}

TEST(JointErrors, KnownOffsetsGiveKnownErrors) {
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  JointFrames truth = Frames(4, 2, 800);
  JointFrames predicted = truth;
  for (int f = 0; f < 4; ++f) {
    truth[f](0, 0) = truth[f](1, 0) = 320;
    truth[f](0, 1) = truth[f](1, 1) = 240;
    predicted[f] = truth[f];
    predicted[f](0, 2) += 10.0 * f;  // joint 0 is 0, 10, 20, 30 mm too far
    predicted[f](1, 0) += 3;         // joint 1 is 3 px right: 3 * 800 / 588.03 mm
  }
  const JointErrors errors = EvaluateJoints(truth, predicted, true, camera);
  EXPECT_EQ(errors.frames, 4);
  EXPECT_NEAR(errors.per_joint_mm[0], 15.0, 1e-9);
  EXPECT_NEAR(errors.per_joint_mm[1], 3 * 800 / 588.03, 1e-9);
  EXPECT_NEAR(errors.mean_error_mm, (15.0 + 3 * 800 / 588.03) / 2, 1e-9);
  EXPECT_NEAR(errors.per_joint_px[0], 0, 1e-12);
  EXPECT_NEAR(errors.per_joint_px[1], 3, 1e-12);
  EXPECT_NEAR(errors.mean_depth_error_mm, 60.0 / 8, 1e-9) << "only joint 0 is off in depth";
  EXPECT_NEAR(errors.mean_depth_bias_mm, 60.0 / 8, 1e-9);
  ASSERT_EQ(errors.per_frame_mm.size(), 4u);
  ASSERT_EQ(errors.per_frame_px.size(), 4u);
  EXPECT_NEAR(errors.per_frame_mm[2], (20.0 + 3 * 800 / 588.03) / 2, 1e-9);
  EXPECT_NEAR(errors.per_frame_px[2], 1.5, 1e-12);
  // Worst joints per frame: 4.08, 10, 20, 30 mm.
  EXPECT_DOUBLE_EQ(errors.SuccessAt(0), 0.0);
  EXPECT_DOUBLE_EQ(errors.SuccessAt(5), 0.25);
  EXPECT_DOUBLE_EQ(errors.SuccessAt(10), 0.5);
  EXPECT_DOUBLE_EQ(errors.SuccessAt(29), 0.75);
  EXPECT_DOUBLE_EQ(errors.SuccessAt(80), 1.0);
  EXPECT_EQ(errors.success_rate.size(), 81u);
}

TEST(JointErrors, UvOnlyPredictionsGetPixelFiguresOnly) {
  JointFrames truth = Frames(2, 3, 700);
  JointFrames predicted = Frames(5, 3, 0);
  for (auto& frame : predicted) frame.col(0) = truth[0].col(0).array() + 4;
  for (auto& frame : predicted) frame.col(1) = truth[0].col(1);
  const JointErrors errors = EvaluateJoints(truth, predicted, false, NyuCameraIntrinsics());
  EXPECT_FALSE(errors.has_depth);
  EXPECT_EQ(errors.frames, 2) << "extra predicted frames are ignored";
  EXPECT_NEAR(errors.mean_error_px, 4, 1e-12);
  EXPECT_TRUE(errors.per_joint_mm.empty());
  EXPECT_DOUBLE_EQ(errors.SuccessAt(3.9), 0.0);
  EXPECT_DOUBLE_EQ(errors.SuccessAt(4), 1.0);
}

TEST(JointErrors, FramesWithoutAPredictionFailEveryThresholdAndStayOutOfTheMeans) {
  JointFrames truth = Frames(4, 2, 800);
  for (JointFrame& frame : truth) {
    frame.col(0).setConstant(320);  // on the optical axis: a depth error is a 3D error of the same size
    frame.col(1).setConstant(240);
  }
  JointFrames predicted = truth;
  predicted[0](0, 2) += 10;  // 10 mm off in frame 1
  predicted[3] = JointFrame::Constant(2, 3, std::numeric_limits<double>::quiet_NaN());
  const JointErrors errors = EvaluateJoints(truth, predicted, true, NyuCameraIntrinsics());
  EXPECT_EQ(errors.frames, 4);
  EXPECT_EQ(errors.missing_frames, 1);
  EXPECT_NEAR(errors.per_joint_mm[0], 10.0 / 3, 1e-9) << "the mean over the three predicted frames";
  EXPECT_DOUBLE_EQ(errors.SuccessAt(0), 0.5);
  EXPECT_DOUBLE_EQ(errors.SuccessAt(80), 0.75) << "the missing frame never succeeds";
  EXPECT_NEAR(errors.per_frame_mm[0], 5, 1e-9);
  EXPECT_TRUE(std::isnan(errors.per_frame_mm[3]) && std::isnan(errors.per_frame_px[3])) << "missing: NaN";
  EXPECT_NEAR(errors.mean_depth_error_mm, 10.0 / 6, 1e-9) << "over the 6 joints of the predicted frames";
  // A frame that is only partly NaN is an error, not a missing frame.
  predicted[3] = truth[3];
  predicted[3](1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(EvaluateJoints(truth, predicted, true, NyuCameraIntrinsics()), Error);
}

TEST(JointErrors, MismatchedInputsAreErrors) {
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  EXPECT_THROW(EvaluateJoints(Frames(3, 14, 700), Frames(2, 14, 700), true, camera), Error);
  EXPECT_THROW(EvaluateJoints(Frames(3, 14, 700), Frames(3, 13, 700), true, camera), Error);
  EXPECT_THROW(EvaluateJoints({}, Frames(3, 14, 700), true, camera), Error);
  EXPECT_THROW(EvaluateJoints(Frames(3, 14, 0), Frames(3, 14, 700), true, camera), Error) << "truth without depth";
}

// The acceptance figures, computed independently of this project on the files in ../shared/data/nyu.
TEST(JointErrors, ReproducesPublishedFiguresOnNyuFrames1To2000) {
  const std::string truth_name = "nyu/nyu_test_groundtruth_label_0001-2000.txt";
  const std::string deep_prior_name = "nyu/DeepPrior++_predictions_0001-2000.txt";
  const std::string paper_name = "nyu/test_predictions.mat";
  for (const std::string& name : {truth_name, deep_prior_name, paper_name}) {
    if (!SharedDataFile(name)) GTEST_SKIP() << MissingSharedData(name);
  }
  const JointFile truth = LoadJointFile(*SharedDataFile(truth_name));
  const JointFile deep_prior = LoadJointFile(*SharedDataFile(deep_prior_name));
  const JointFile paper = LoadJointFile(*SharedDataFile(paper_name));
  ASSERT_EQ(truth.uvd.size(), 2000u);
  ASSERT_EQ(paper.uvd.size(), 8252u);
  ASSERT_FALSE(paper.has_depth);

  const JointErrors deep = EvaluateJoints(truth.uvd, deep_prior.uvd, true, NyuCameraIntrinsics());
  EXPECT_NEAR(deep.mean_error_mm, 7.35, 0.005);
  EXPECT_NEAR(deep.SuccessAt(20), 0.820, 0.0005);
  EXPECT_NEAR(deep.SuccessAt(40), 0.965, 0.0005);
  EXPECT_NEAR(deep.SuccessAt(80), 0.993, 0.0005);

  const JointErrors ours = EvaluateJoints(truth.uvd, paper.uvd, false, NyuCameraIntrinsics());
  EXPECT_NEAR(ours.mean_error_px, 6.02, 0.005);
}

}  // namespace
}  // namespace handpose
