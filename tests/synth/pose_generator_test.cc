#include "handpose/synth/pose_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"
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

// Two whole example poses (as fitted to labelled captures): every draw starts from one of them, lies
// within a few spreads of it in place, orientation and angles, and outside the random generator's
// own depth range if the example does.
TEST(RandomHandPose, ExamplePosesGiveTheirDistribution) {
  PoseGeneratorOptions options;
  options.min_depth_mm = 1000;  // not used with examples
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  PoseCoefficients open = PoseCoefficients::Zero(), bent = PoseCoefficients::Zero();
  open.head<3>() << -110, 50, 760;
  open.segment<3>(coeff::kOrientationX) << 0.8, -0.5, 0.2;
  bent.head<3>() << 200, -120, 1000;  // far from open: each draw is told apart by its position
  bent.segment<3>(coeff::kOrientationX) << 0.1, 0.2, -0.3;
  for (int i = coeff::kWristTheta; i < kPoseCoefficientCount; ++i) {
    const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(i)];
    bent[i] = info.lower + 0.7 * (info.upper - info.lower);
  }
  options.example_poses = {open, bent};
  Rng rng(11);
  int near_open = 0;
  for (int n = 0; n < 200; ++n) {
    const PoseCoefficients pose = RandomHandPose(options, camera, rng);
    const PoseCoefficients& example = (pose.head<3>() - open.head<3>()).norm() < (pose.head<3>() - bent.head<3>()).norm() ? open : bent;
    near_open += &example == &open ? 1 : 0;
    EXPECT_LT((pose.head<3>() - example.head<3>()).cwiseAbs().maxCoeff(), 5 * options.example_position_spread_mm) << n;
    const Eigen::Vector3d a = pose.segment<3>(coeff::kOrientationX), b = example.segment<3>(coeff::kOrientationX);
    const Eigen::Quaterniond qa(Eigen::AngleAxisd(a.norm(), a.normalized())), qb(Eigen::AngleAxisd(b.norm(), b.normalized()));
    EXPECT_LT(qa.angularDistance(qb), 5 * options.example_rotation_spread) << n;
    for (int i = coeff::kWristTheta; i < kPoseCoefficientCount; ++i) {
      const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(i)];
      ASSERT_LE(std::abs(pose[i] - example[i]), 5 * options.example_angle_spread * (info.upper - info.lower) + 1e-12) << n << " " << i;
    }
  }
  EXPECT_GT(near_open, 60);
  EXPECT_LT(near_open, 140);
  // Without spread, a draw is an example itself.
  options.example_position_spread_mm = options.example_rotation_spread = options.example_angle_spread = 0;
  options.example_poses = {bent};
  Rng exact_rng(2);
  EXPECT_LT((RandomHandPose(options, camera, exact_rng) - bent).cwiseAbs().maxCoeff(), 1e-9);
}

// With both mix probabilities at 1 and no spread, every draw keeps one example's position and wrist,
// takes its orientation whole from one of the examples and each digit's angles whole from one; and
// the parts do come from different examples (about half the time for each, with two examples). With
// random orientations instead, no orientation is an example's and they reach past a half turn.
TEST(RandomHandPose, ExampleMixingTakesOrientationAndDigitsFromOtherExamples) {
  PoseGeneratorOptions options;
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  PoseCoefficients open = PoseCoefficients::Zero(), bent = PoseCoefficients::Zero();
  open.head<3>() << -110, 50, 760;
  open.segment<3>(coeff::kOrientationX) << 0.8, -0.5, 0.2;
  bent.head<3>() << 200, -120, 1000;
  bent.segment<3>(coeff::kOrientationX) << 0.1, 0.2, -0.3;
  for (int i = coeff::kWristTheta; i < kPoseCoefficientCount; ++i) {
    const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(i)];
    open[i] = info.lower + 0.4 * (info.upper - info.lower);
    bent[i] = info.lower + 0.7 * (info.upper - info.lower);
  }
  options.example_poses = {open, bent};
  options.example_position_spread_mm = options.example_rotation_spread = options.example_angle_spread = 0;
  options.max_sphere_overlap_mm = -1;
  options.example_orientation_mix_probability = 1;
  options.example_digit_mix_probability = 1;
  // Each digit's coefficients: its angles and its twist.
  std::vector<std::vector<int>> digits = {{coeff::kThumbTheta, coeff::kThumbPhi, coeff::kThumbK1Theta, coeff::kThumbK1Phi,
                                           coeff::kThumbK2Phi, coeff::kThumbTwist}};
  for (int f = 0; f < coeff::kFingerCount; ++f) {
    digits.push_back({coeff::FingerTwist(f)});
    for (int i = coeff::FingerRootTheta(f); i <= coeff::FingerKnuckleEnd(f); ++i) digits.back().push_back(i);
  }
  // Which example a group of coefficients equals: 0 open, 1 bent, -1 neither.
  const auto source = [&](const PoseCoefficients& pose, const std::vector<int>& group) {
    for (int e = 0; e < 2; ++e) {
      bool equal = true;
      for (const int i : group) equal = equal && std::abs(pose[i] - options.example_poses[e][i]) < 1e-12;
      if (equal) return e;
    }
    return -1;
  };
  std::vector<int> base_group = {coeff::kPositionX, coeff::kPositionY, coeff::kPositionZ, coeff::kWristTheta,
                                 coeff::kWristPhi};
  const std::vector<int> orientation_group = {coeff::kOrientationX, coeff::kOrientationY, coeff::kOrientationZ};
  Rng rng(8);
  int orientation_from_other = 0, digits_from_other = 0;
  constexpr int kDraws = 200;
  for (int n = 0; n < kDraws; ++n) {
    const PoseCoefficients pose = RandomHandPose(options, camera, rng);
    const int base = source(pose, base_group);
    ASSERT_GE(base, 0) << n;
    const int orientation = source(pose, orientation_group);
    ASSERT_GE(orientation, 0) << n;
    orientation_from_other += orientation != base ? 1 : 0;
    for (const std::vector<int>& digit : digits) {
      const int from = source(pose, digit);
      ASSERT_GE(from, 0) << n;
      digits_from_other += from != base ? 1 : 0;
    }
  }
  EXPECT_GT(orientation_from_other, kDraws / 4);
  EXPECT_LT(orientation_from_other, 3 * kDraws / 4);
  EXPECT_GT(digits_from_other, 5 * kDraws / 4);
  EXPECT_LT(digits_from_other, 15 * kDraws / 4);
  // Random orientations instead: each within max_rotation of the rest pose, none an example's.
  options.example_orientation_mix_probability = 0;
  options.example_random_orientation_probability = 1;
  options.max_rotation = 3.14159;
  int beyond_half_turn = 0;
  for (int n = 0; n < kDraws; ++n) {
    const PoseCoefficients pose = RandomHandPose(options, camera, rng);
    ASSERT_GE(source(pose, base_group), 0) << n;
    EXPECT_EQ(source(pose, orientation_group), -1) << n;
    const double angle = pose.segment<3>(coeff::kOrientationX).norm();
    EXPECT_LE(angle, options.max_rotation + 1e-9) << n;
    beyond_half_turn += angle > 3.14159 / 2 ? 1 : 0;
  }
  EXPECT_GT(beyond_half_turn, kDraws / 4);
  options.example_random_orientation_probability = -0.1;
  EXPECT_THROW(options.Check(), Error);
  options.example_random_orientation_probability = 0;
  options.example_digit_mix_probability = 1.5;
  EXPECT_THROW(options.Check(), Error);
}

TEST(RandomHandPose, ExamplePosesKeepTheChecksAndRefuseBadInput) {
  PoseGeneratorOptions options;
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  PoseCoefficients example = PoseCoefficients::Zero();
  example.head<3>() << 0, 0, 800;
  options.example_poses = {example};
  options.example_position_spread_mm = 100;
  options.position_allowed = [](const Eigen::Vector3d& position) { return position.x() > 0; };
  Rng rng(4);
  for (int n = 0; n < 100; ++n) EXPECT_GT(RandomHandPose(options, camera, rng).x(), 0) << n;
  options.example_poses[0][coeff::kThumbTheta] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(options.Check(), Error);
  options.example_poses[0][coeff::kThumbTheta] = 0;
  options.example_angle_spread = -0.1;
  EXPECT_THROW(options.Check(), Error);
}

}  // namespace
}  // namespace handpose
