#include "handpose/ik/ik_objective.h"

#include <gtest/gtest.h>

#include <cmath>

#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"
#include "handpose/ik/make_pose_record.h"
#include "testing/libhand_model.h"

namespace handpose {
namespace {

// The depth residual of one 3D target at the keypoint's own (u, v), `offset_mm` nearer than it.
double DepthResidual(const IkObjectiveOptions& options, double offset_mm) {
  const HandModel& model = testing::DefaultHandModel();
  const IkObjective objective(model, NyuCameraIntrinsics(), options);
  PoseCoefficients pose = PoseCoefficients::Zero();
  pose.head<3>() << 10, -5, 650;
  const int keypoint = NyuEvaluationKeypoints(model)[0];
  IkTarget target;
  target.keypoint = keypoint;
  target.uvd = XyzToUvd(objective.camera(), model.KeypointPositions(pose, 1.0)[static_cast<std::size_t>(keypoint)]);
  target.uvd.z() -= offset_mm;
  target.has_depth = true;
  std::vector<RigidTransform<double>> joints;
  double residuals[3];
  objective.Residuals(pose.data(), 1.0, {target}, joints, residuals);
  EXPECT_NEAR(residuals[0], 0, 1e-9);
  EXPECT_NEAR(residuals[1], 0, 1e-9);
  return residuals[2];
}

TEST(IkObjective, DepthResidualIsLinearWithoutOcclusionTolerance) {
  IkObjectiveOptions options;
  EXPECT_NEAR(DepthResidual(options, 30), 30, 1e-9) << "keypoint 30 mm behind its target";
  EXPECT_NEAR(DepthResidual(options, -30), -30, 1e-9) << "30 mm in front";
}

TEST(IkObjective, KeypointsBehindTheirTargetPayASaturatingResidual) {
  IkObjectiveOptions options;
  options.occlusion_tolerance_mm = 20;
  EXPECT_NEAR(DepthResidual(options, 30), 20 * 30 / std::sqrt(20.0 * 20 + 30 * 30), 1e-9);
  EXPECT_LT(DepthResidual(options, 300), 20) << "never more than tau";
  EXPECT_NEAR(DepthResidual(options, -30), -30, 1e-9) << "in front of the seen surface: linear";
  EXPECT_NEAR(DepthResidual(options, 0.01), 0.01, 1e-6) << "slope 1 at 0 on both sides";
  options.occlusion_tolerance_mm = -1;
  EXPECT_THROW(options.Check(), Error);
}

TEST(IkObjective, KeypointsInFrontOfTheirTargetSaturateAtTheirOwnTolerance) {
  IkObjectiveOptions options;
  options.occlusion_tolerance_mm = 20;
  options.front_tolerance_mm = 40;
  EXPECT_NEAR(DepthResidual(options, -30), -40 * 30 / std::sqrt(40.0 * 40 + 30 * 30), 1e-9);
  EXPECT_GT(DepthResidual(options, -300), -40) << "never more than its tau";
  EXPECT_NEAR(DepthResidual(options, 30), 20 * 30 / std::sqrt(20.0 * 20 + 30 * 30), 1e-9) << "behind: unchanged";
  EXPECT_NEAR(DepthResidual(options, -0.01), -0.01, 1e-6) << "slope 1 at 0";
  options.occlusion_tolerance_mm = 0;
  EXPECT_NEAR(DepthResidual(options, 30), 30, 1e-9) << "each side on its own";
  options.front_tolerance_mm = -1;
  EXPECT_THROW(options.Check(), Error);
}

// The image residuals of one 2D target moved by (du, dv) px from the keypoint's own (u, v).
Eigen::Vector2d ImageResidual(const IkObjectiveOptions& options, double du, double dv) {
  const HandModel& model = testing::DefaultHandModel();
  const IkObjective objective(model, NyuCameraIntrinsics(), options);
  PoseCoefficients pose = PoseCoefficients::Zero();
  pose.head<3>() << 10, -5, 650;
  IkTarget target;
  target.keypoint = NyuEvaluationKeypoints(model)[3];
  target.uvd = XyzToUvd(objective.camera(), model.KeypointPositions(pose, 1.0)[static_cast<std::size_t>(target.keypoint)]);
  target.uvd.x() -= du;
  target.uvd.y() -= dv;
  target.has_depth = false;
  target.confidence = 0.25;  // residuals scale with sqrt(confidence) = 0.5
  std::vector<RigidTransform<double>> joints;
  double residuals[3];
  objective.Residuals(pose.data(), 1.0, {target}, joints, residuals);
  EXPECT_EQ(residuals[2], 0);
  return {residuals[0], residuals[1]};
}

TEST(IkObjective, TheArticulationPriorAddsOneResidualAnAngleWhileSet) {
  const HandModel& model = testing::DefaultHandModel();
  IkObjectiveOptions options;
  options.articulation_prior_weight = 4;
  IkObjective objective(model, NyuCameraIntrinsics(), options);
  PoseCoefficients pose = PoseCoefficients::Zero();
  pose.head<3>() << 10, -5, 650;
  IkTarget target;
  target.keypoint = NyuEvaluationKeypoints(model)[0];
  target.uvd = XyzToUvd(objective.camera(), model.KeypointPositions(pose, 1.0)[static_cast<std::size_t>(target.keypoint)]);
  target.has_depth = true;
  const std::vector<IkTarget> targets = {target};
  EXPECT_EQ(objective.ResidualCount(1), 3) << "no prior set";
  const double without = objective.Value(pose, 1.0, targets);

  PoseCoefficients prior = pose;
  prior[coeff::kThumbPhi] = 0.1;
  prior[coeff::FingerKnuckleMid(2)] = -0.2;
  prior[coeff::kPositionX] = 50;  // position and orientation are not the prior's
  objective.SetArticulationPrior(prior);
  EXPECT_EQ(objective.ResidualCount(1), 3 + IkObjective::kPriorResidualCount);
  EXPECT_NEAR(objective.Value(pose, 1.0, targets) - without, 4 * (0.1 * 0.1 + 0.2 * 0.2), 1e-9);
  std::vector<RigidTransform<double>> joints;
  std::vector<double> residuals(static_cast<std::size_t>(objective.ResidualCount(1)));
  objective.Residuals(pose.data(), 1.0, targets, joints, residuals.data());
  EXPECT_NEAR(residuals[3 + coeff::kThumbPhi - coeff::kWristTheta], 2 * -0.1, 1e-12);

  objective.ClearArticulationPrior();
  EXPECT_EQ(objective.ResidualCount(1), 3);
  EXPECT_EQ(objective.Value(pose, 1.0, targets), without);
  PoseCoefficients bad = prior;
  bad[coeff::kThumbPhi] = std::nan("");
  EXPECT_THROW(objective.SetArticulationPrior(bad), Error);
  options.articulation_prior_weight = -1;
  EXPECT_THROW(options.Check(), Error);
}

TEST(IkObjective, FarImageTargetsPayASaturatingResidualAlongTheirDirection) {
  IkObjectiveOptions options;
  const Eigen::Vector2d plain = ImageResidual(options, 30, -40);
  EXPECT_NEAR(plain.x(), 0.5 * 30, 1e-6);
  EXPECT_NEAR(plain.y(), 0.5 * -40, 1e-6);
  options.image_tolerance_px = 20;
  const Eigen::Vector2d saturated = ImageResidual(options, 30, -40);  // 50 px off
  EXPECT_NEAR(saturated.norm(), 0.5 * 20 * 50 / std::sqrt(20.0 * 20 + 50 * 50), 1e-6);
  EXPECT_NEAR(saturated.normalized().dot(plain.normalized()), 1, 1e-9) << "same direction";
  EXPECT_LT(ImageResidual(options, 3000, 0).norm(), 0.5 * 20) << "never more than tau";
  EXPECT_NEAR(ImageResidual(options, 0.01, 0).x(), 0.5 * 0.01, 1e-6) << "slope 1 at 0";
  options.image_tolerance_px = -1;
  EXPECT_THROW(options.Check(), Error);
}

}  // namespace
}  // namespace handpose
