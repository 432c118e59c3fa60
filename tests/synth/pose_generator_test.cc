#include "handpose/synth/pose_generator.h"

#include <gtest/gtest.h>

#include "handpose/core/camera_presets.h"
#include "testing/libhand_model.h"

namespace handpose {
namespace {

// The orientation's rotation of a fixed "forearm" axis (+y, pointing down in the image at rest).
Eigen::Vector3d ForearmOf(const PoseCoefficients& pose) {
  const Eigen::Vector3d omega = pose.segment<3>(coeff::kOrientationX);
  const double angle = omega.norm();
  const Eigen::Matrix3d rotation =
      angle > 0 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  return rotation * Eigen::Vector3d::UnitY();
}

TEST(RandomHandPose, ForearmsDoNotPointAtTheCameraWhenAsked) {
  PoseGeneratorOptions options;
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  Rng free_rng(3);
  int towards = 0;
  for (int i = 0; i < 300; ++i) towards += -ForearmOf(RandomHandPose(options, camera, free_rng)).z() > 0.4 ? 1 : 0;
  EXPECT_GT(towards, 10) << "without the constraint some forearms point at the camera";
  options.forearm_direction = ForearmOf;
  Rng rng(3);
  for (int i = 0; i < 300; ++i) {
    const PoseCoefficients pose = RandomHandPose(options, camera, rng);
    EXPECT_LE(-ForearmOf(pose).z(), options.max_forearm_towards_camera + 1e-12) << "pose " << i;
    for (int c = coeff::kWristTheta; c < kPoseCoefficientCount; ++c) {
      const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(c)];
      ASSERT_GE(pose[c], info.lower);
      ASSERT_LE(pose[c], info.upper);
    }
  }
}

TEST(RandomHandPose, PositionsStayWhereAllowed) {
  PoseGeneratorOptions options;
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  const auto right_half = [](const Eigen::Vector3d& position) { return position.x() > 0; };
  Rng free_rng(5);
  int left = 0;
  for (int i = 0; i < 200; ++i) left += right_half(RandomHandPose(options, camera, free_rng).head<3>()) ? 0 : 1;
  EXPECT_GT(left, 50) << "unconstrained, about half the positions lie left of the axis";
  options.position_allowed = right_half;
  Rng rng(5);
  for (int i = 0; i < 200; ++i) EXPECT_GT(RandomHandPose(options, camera, rng).x(), 0) << "pose " << i;
  // A sequence eases between allowed keyframes, so a convex region holds every frame.
  Rng motion_rng(6);
  for (const PoseCoefficients& pose : RandomHandMotion(options, camera, 100, motion_rng)) EXPECT_GT(pose.x(), 0);
}

TEST(RandomHandPose, FingersDoNotPassThroughEachOtherWhenAsked) {
  const HandModel& model = testing::DefaultHandModel();
  PoseGeneratorOptions options;
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  const auto overlap = [&model](const PoseCoefficients& pose) { return model.InterpenetrationPenalty(pose); };
  Rng free_rng(7);
  int overlapping = 0;
  for (int i = 0; i < 100; ++i) overlapping += overlap(RandomHandPose(options, camera, free_rng)) > 3 ? 1 : 0;
  EXPECT_GT(overlapping, 30) << "uniform joint angles often pass fingers through each other";
  options.sphere_overlap = overlap;
  Rng rng(7);
  for (int i = 0; i < 100; ++i) EXPECT_LE(overlap(RandomHandPose(options, camera, rng)), options.max_sphere_overlap_mm) << "pose " << i;
  // A sequence checks the motion between keyframes too, not only the keyframes.
  Rng motion_rng(8);
  const std::vector<PoseCoefficients> motion = RandomHandMotion(options, camera, 120, motion_rng);
  for (std::size_t f = 0; f < motion.size(); ++f) EXPECT_LE(overlap(motion[f]), options.max_sphere_overlap_mm) << "frame " << f;
  // Negative: not checked, the stream as without the function.
  options.max_sphere_overlap_mm = -1;
  Rng unchecked_rng(7);
  Rng reference_rng(7);
  PoseGeneratorOptions reference;
  EXPECT_EQ(RandomHandPose(options, camera, unchecked_rng), RandomHandPose(reference, camera, reference_rng));
}

}  // namespace
}  // namespace handpose
