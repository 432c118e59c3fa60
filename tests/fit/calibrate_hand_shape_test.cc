#include "handpose/fit/calibrate_hand_shape.h"

#include <cmath>

#include <gtest/gtest.h>

#include "fit_test_scene.h"
#include "handpose/core/error.h"
#include "testing/libhand_model.h"

namespace handpose {
namespace {

// Two cameras on the hand: in front and from the side, as fit-dataset's rigs place them.
std::vector<Camera> TwoCameras() {
  Camera front;
  front.intrinsics = testing::HalfNyuCamera();
  Camera side = front;
  side.camera_to_reference = Eigen::Translation3d(-300, 0, 200) * Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY());
  return {front, side};
}

// ... and a third from the other side, as the paper's rig.
std::vector<Camera> ThreeCameras() {
  std::vector<Camera> cameras = TwoCameras();
  Camera other = cameras.front();
  other.camera_to_reference = Eigen::Translation3d(300, 0, 200) * Eigen::AngleAxisd(-0.6, Eigen::Vector3d::UnitY());
  cameras.push_back(other);
  return cameras;
}

// A user whose hand differs from the model's: smaller, with longer and shorter fingers.
HandShape TrueShape() {
  HandShape shape;
  shape.scale = 0.9;
  shape.finger_lengths.factor = {1.06, 0.95, 1.04, 0.96, 1.05};
  return shape;
}

// Poses that spread: the test pose turned and with its fingers in other places.
std::vector<PoseCoefficients> SpreadPoses() {
  std::vector<PoseCoefficients> poses;
  for (int k = 0; k < 4; ++k) {
    PoseCoefficients pose = testing::TestHandPose();
    pose[coeff::kOrientationY] = -0.4 + 0.25 * k;
    pose[coeff::kOrientationX] = 0.2 - 0.1 * k;
    pose[coeff::FingerKnuckleMid(k)] = -0.2 * k;
    pose[coeff::kThumbPhi] = 0.1 * k;
    poses.push_back(pose);
  }
  return poses;
}

double MeanKeypointDistance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double sum = 0;
  for (std::size_t k = 0; k < a.size(); ++k) sum += (a[k] - b[k]).norm();
  return sum / static_cast<double>(a.size());
}

// pose rendered by every camera with the user's model at its scale.
CalibrationFrame RenderCalibrationFrame(const EglContext& context, const HandModel& user, double scale,
                                        const std::vector<Camera>& cameras, const PoseCoefficients& pose) {
  DepthRenderer renderer(context, user, testing::HandOnlyRendererOptions());
  CalibrationFrame frame;
  for (const Camera& camera : cameras) {
    TileLayout layout;
    layout.camera = camera.intrinsics;
    layout.camera_from_model = camera.camera_to_reference.inverse();
    layout.tiles_per_row = 1;
    renderer.RenderTiles(std::span<const PoseCoefficients>(&pose, 1), scale, layout);
    const cv::Mat depth = renderer.ReadTiles();
    cv::Mat depth16;
    depth.convertTo(depth16, CV_16UC1);
    frame.depth.push_back(depth16);
    frame.masks.push_back(depth > 0);
  }
  return frame;
}

TEST(FitObjectiveShape, SetShapeScoresAsAnObjectiveOfTheShapedModel) {
  const EglContext context;
  const HandModel& base = testing::DefaultHandModel();
  HandShape shape = TrueShape();
  shape.thickness_offset_mm = 2;
  const HandModel shaped = ApplyHandShape(base, shape);
  const std::vector<Camera> cameras = TwoCameras();
  const CalibrationFrame frame = RenderCalibrationFrame(context, shaped, shape.scale, cameras, testing::TestHandPose());
  // The whole mesh drawn, so that both objectives draw the same triangles.
  FitObjectiveOptions options;
  options.triangles = 0;
  FitObjective reshaped(context, base, cameras, options);
  reshaped.SetShape(shape);
  FitObjective made_shaped(context, shaped, cameras, options);
  HandShape scale_only;
  scale_only.scale = shape.scale;
  made_shaped.SetShape(scale_only);
  Eigen::MatrixXd poses(kPoseCoefficientCount, 3);
  for (int i = 0; i < 3; ++i) {
    poses.col(i) = testing::TestHandPose();
    poses(coeff::kPositionX, i) += 3.0 * i;
  }
  Eigen::VectorXd a, b;
  reshaped.SetFrame(frame.depth, frame.masks);
  reshaped.Evaluate(poses, a);
  made_shaped.SetFrame(frame.depth, frame.masks);
  made_shaped.Evaluate(poses, b);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], 1e-4 * b[i]) << "pose " << i;
  EXPECT_LT(a[0], 2.0) << "the true pose and shape explain the frame (to the tiles' resolution)";
  EXPECT_GT(a[2], a[0] + 0.3) << "a moved pose explains it worse";
  // Keypoints and P(C) are the shaped model's too.
  EXPECT_EQ(reshaped.model().KeypointPositions(testing::TestHandPose(), shape.scale),
            shaped.KeypointPositions(testing::TestHandPose(), shape.scale));
  // Back to the model's own shape: the frame is explained worse.
  reshaped.SetShape(HandShape{});
  EXPECT_GT(reshaped.EvaluateTerms(testing::TestHandPose()).total, a[0] + 1.0);
  HandShape bad;
  bad.scale = 0;
  EXPECT_THROW(reshaped.SetShape(bad), Error);
}

TEST(CalibrateHandShape, MovesTheShapeOfFittedFramesTowardsTheTruth) {
  const EglContext context;
  const HandModel& base = testing::DefaultHandModel();
  HandShape truth;
  truth.scale = 0.9;
  const HandModel user = ApplyHandShape(base, truth);
  const std::vector<Camera> cameras = ThreeCameras();
  FitObjective objective(context, base, cameras);
  // The poses as a fit with a start shape 4 % too large leaves them (fit-dataset's scale search
  // leaves the start about that near). Such poses favour their shape: the estimate moves towards
  // the truth, not all the way (docs/results.md, "Model fitting").
  HandShape start;
  start.scale = 0.936;
  objective.SetShape(start);
  std::vector<CalibrationFrame> frames;
  FitFrameOptions fit;
  fit.global_generations = 10;
  fit.swarm.max_generations = 30;
  fit.simplex.max_evaluations = 300;
  for (const PoseCoefficients& pose : SpreadPoses()) {
    frames.push_back(RenderCalibrationFrame(context, user, truth.scale, cameras, pose));
    objective.SetFrame(frames.back().depth, frames.back().masks);
    frames.back().pose = FitFrame(objective, pose, fit).pose;
  }
  HandShapeCalibrationOptions options;
  options.rounds = 2;
  const HandShapeCalibrationResult result = CalibrateHandShape(objective, frames, start, options);
  EXPECT_LT(std::abs(result.shape.scale - truth.scale), start.scale - truth.scale) << result.shape.scale;
  for (std::size_t f = 0; f < truth.finger_lengths.factor.size(); ++f) {
    EXPECT_NEAR(result.shape.finger_lengths.factor[f], truth.finger_lengths.factor[f], 0.04) << "finger " << f;
  }
  EXPECT_NEAR(result.shape.thickness_offset_mm, truth.thickness_offset_mm, 1.5);
  EXPECT_LT(result.value, result.start_value);
  EXPECT_EQ(result.poses.size(), frames.size());
  EXPECT_EQ(objective.shape().scale, result.shape.scale) << "the objective is left with the estimate";

  // The check that can fail: the frames fitted with a wrong shape on purpose (scale 1.15 for this
  // 0.9 hand) are explained worse, and their keypoints are farther from the truth, than with the
  // estimate.
  const auto fitted_error = [&](const HandShape& shape, double& objective_sum) {
    objective.SetShape(shape);
    double error = 0;
    objective_sum = 0;
    const std::vector<PoseCoefficients> truth_poses = SpreadPoses();
    for (std::size_t k = 0; k < frames.size(); ++k) {
      objective.SetFrame(frames[k].depth, frames[k].masks);
      const FitFrameResult refit = FitFrame(objective, frames[k].pose, fit);
      objective_sum += refit.terms.total;
      error += MeanKeypointDistance(objective.model().KeypointPositions(refit.pose, shape.scale),
                                    user.KeypointPositions(truth_poses[k], truth.scale));
    }
    return error / static_cast<double>(frames.size());
  };
  HandShape wrong;
  wrong.scale = 1.15;
  double estimated_objective = 0, wrong_objective = 0;
  const double estimated_error = fitted_error(result.shape, estimated_objective);
  const double wrong_error = fitted_error(wrong, wrong_objective);
  EXPECT_GT(wrong_error, 2 * estimated_error) << estimated_error << " mm with the estimate";
  EXPECT_GT(wrong_objective, 1.5 * estimated_objective);
}

TEST(CalibrateHandShape, BadOptionsAndNoFramesAreErrors) {
  const EglContext context;
  FitObjective objective(context, testing::DefaultHandModel(), TwoCameras());
  EXPECT_THROW(CalibrateHandShape(objective, {}, HandShape{}), Error);
  HandShapeCalibrationOptions options;
  options.rounds = -1;
  EXPECT_THROW(options.Check(), Error);
  options = {};
  options.min_scale = 1.2;
  options.max_scale = 1.1;
  EXPECT_THROW(options.Check(), Error);
  options = {};
  options.shape_evaluations = 3;
  EXPECT_THROW(options.Check(), Error);
  options = {};
  options.max_thickness_mm = 12;
  EXPECT_THROW(options.Check(), Error);
}

TEST(ChooseCalibrationFrames, SpreadsOverThePoses) {
  std::vector<PoseCoefficients> poses(10, testing::TestHandPose());
  // Frames 3 and 7 differ from the rest; the others are alike.
  poses[3][coeff::kOrientationY] = 1.0;
  poses[7][coeff::FingerPhi(2)] = -1.2;
  EXPECT_EQ(ChooseCalibrationFrames(poses, 3), (std::vector<int>{0, 3, 7}));
  EXPECT_EQ(ChooseCalibrationFrames(poses, 20).size(), 10u) << "all, when fewer than asked";
  EXPECT_THROW(ChooseCalibrationFrames(poses, 0), Error);
}

}  // namespace
}  // namespace handpose
