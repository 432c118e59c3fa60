#include "handpose/synth/pose_generator.h"

#include <algorithm>
#include <cmath>

#include "handpose/core/error.h"

namespace handpose {

void PoseGeneratorOptions::Check() const {
  CheckInput(min_depth_mm > 0 && max_depth_mm >= min_depth_mm, "PoseGeneratorOptions", "depths must be positive and ordered");
  CheckInput(max_rotation >= 0 && max_rotation <= 3.14159, "PoseGeneratorOptions", "max_rotation must lie in [0, pi]");
  CheckInput(named_pose_probability >= 0 && named_pose_probability <= 1, "PoseGeneratorOptions",
             "named_pose_probability must lie in [0, 1]");
  CheckInput(angle_spread >= 0, "PoseGeneratorOptions", "angle_spread must be >= 0");
  CheckInput(partly_out_of_view_probability >= 0 && partly_out_of_view_probability <= 1, "PoseGeneratorOptions",
             "partly_out_of_view_probability must lie in [0, 1]");
  CheckInput(keyframe_interval >= 1, "PoseGeneratorOptions", "keyframe_interval must be >= 1");
}

namespace {

// A depth, then a pixel well inside the image (or, now and then, on its border), back-projected.
Eigen::Vector3d RandomHandPosition(const PoseGeneratorOptions& options, const CameraIntrinsics& camera, Rng& rng) {
  const double z = rng.Uniform(options.min_depth_mm, options.max_depth_mm);
  const double margin = 0.15;
  double u = rng.Uniform(margin * camera.width, (1 - margin) * camera.width);
  double v = rng.Uniform(margin * camera.height, (1 - margin) * camera.height);
  if (rng.Uniform() < options.partly_out_of_view_probability) {
    // On one of the four borders, the hand's centre at most 5 % of the image beyond it.
    const bool horizontal = rng.Uniform() < 0.5;
    const bool low_side = rng.Uniform() < 0.5;
    const double across = rng.Uniform(-0.05, 0.05);
    const double at = low_side ? across : 1 + across;
    if (horizontal) {
      u = at * camera.width;
    } else {
      v = at * camera.height;
    }
  }
  return UvdToXyz(camera, Eigen::Vector3d(u, v, z));
}

}  // namespace

PoseCoefficients RandomHandPose(const PoseGeneratorOptions& options, const CameraIntrinsics& camera, Rng& rng) {
  options.Check();
  PoseCoefficients pose = PoseCoefficients::Zero();
  const bool named = !options.named_poses.empty() && rng.Uniform() < options.named_pose_probability;
  const PoseCoefficients* base = named ? &options.named_poses[rng.UniformIndex(options.named_poses.size())] : nullptr;
  for (int i = coeff::kWristTheta; i < kPoseCoefficientCount; ++i) {
    const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(i)];
    const double centre = base ? (*base)[i] : rng.Uniform(info.lower, info.upper);
    pose[i] = std::clamp(centre + rng.Normal(0, options.angle_spread * (info.upper - info.lower)), info.lower, info.upper);
  }
  // Orientation: a random axis, an angle up to max_rotation (drawn again while the forearm would
  // point at the camera; a bounded number of tries keeps the stream's length bounded).
  constexpr int kOrientationTries = 20;
  for (int attempt = 0; attempt < kOrientationTries; ++attempt) {
    Eigen::Vector3d axis(rng.Normal(), rng.Normal(), rng.Normal());
    axis.normalize();
    pose.segment<3>(coeff::kOrientationX) = axis * rng.Uniform(0, options.max_rotation);
    if (!options.forearm_direction) break;
    if (-options.forearm_direction(pose).normalized().z() <= options.max_forearm_towards_camera) break;
  }
  // Position: a depth, then a pixel well inside the image, back-projected (drawn again while
  // position_allowed rejects it; bounded tries as above).
  constexpr int kPositionTries = 200;
  for (int attempt = 0; attempt < kPositionTries; ++attempt) {
    pose.segment<3>(coeff::kPositionX) = RandomHandPosition(options, camera, rng);
    if (!options.position_allowed || options.position_allowed(pose.segment<3>(coeff::kPositionX))) break;
  }
  return pose;
}

std::vector<PoseCoefficients> RandomHandMotion(const PoseGeneratorOptions& options, const CameraIntrinsics& camera, int frames,
                                               Rng& rng) {
  CheckInput(frames >= 1, "RandomHandMotion", "frames must be >= 1");
  std::vector<PoseCoefficients> poses;
  PoseCoefficients from = RandomHandPose(options, camera, rng);
  PoseCoefficients to = RandomHandPose(options, camera, rng);
  for (int f = 0; f < frames; ++f) {
    const int step = f % options.keyframe_interval;
    if (f > 0 && step == 0) {
      from = to;
      to = RandomHandPose(options, camera, rng);
    }
    const double t = static_cast<double>(step) / options.keyframe_interval;
    const double eased = t * t * (3 - 2 * t);  // smoothstep: zero velocity at keyframes
    poses.push_back(from + eased * (to - from));
  }
  return poses;
}

}  // namespace handpose
