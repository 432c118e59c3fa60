#include "handpose/synth/pose_generator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Geometry>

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
  CheckInput(example_position_spread_mm >= 0 && example_rotation_spread >= 0 && example_angle_spread >= 0,
             "PoseGeneratorOptions", "the example spreads must be >= 0");
  CheckInput(example_orientation_mix_probability >= 0 && example_orientation_mix_probability <= 1 &&
                 example_digit_mix_probability >= 0 && example_digit_mix_probability <= 1 &&
                 example_random_orientation_probability >= 0 && example_random_orientation_probability <= 1,
             "PoseGeneratorOptions", "the example mix probabilities must lie in [0, 1]");
  for (std::size_t k = 0; k < example_poses.size(); ++k) {
    CheckPoseCoefficients(example_poses[k], "PoseGeneratorOptions: example pose " + std::to_string(k + 1));
  }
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

bool ChecksOverlap(const PoseGeneratorOptions& options) {
  return options.sphere_overlap && options.max_sphere_overlap_mm >= 0;
}

// The joint angles (wrist and fingers): around a named pose or uniform, with a spread.
void DrawJointAngles(const PoseGeneratorOptions& options, Rng& rng, PoseCoefficients& pose) {
  const bool named = !options.named_poses.empty() && rng.Uniform() < options.named_pose_probability;
  const PoseCoefficients* base = named ? &options.named_poses[rng.UniformIndex(options.named_poses.size())] : nullptr;
  for (int i = coeff::kWristTheta; i < kPoseCoefficientCount; ++i) {
    const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(i)];
    const double centre = base ? (*base)[i] : rng.Uniform(info.lower, info.upper);
    pose[i] = std::clamp(centre + rng.Normal(0, options.angle_spread * (info.upper - info.lower)), info.lower, info.upper);
  }
}

// An unnormalised random direction: three normal draws, one a statement and z first, since the order
// of a call's arguments is the compiler's.
Eigen::Vector3d RandomDirection(Rng& rng) {
  const double z = rng.Normal();
  const double y = rng.Normal();
  const double x = rng.Normal();
  return {x, y, z};
}

// A rotation vector about a random axis through an angle up to max_rotation from the rest pose
// (palm to the camera).
Eigen::Vector3d RandomOrientation(const PoseGeneratorOptions& options, Rng& rng) {
  Eigen::Vector3d axis = RandomDirection(rng);
  axis.normalize();
  return axis * rng.Uniform(0, options.max_rotation);
}

// True with probability p; draws a number only when p > 0, so unused options keep the stream.
bool Chance(double p, Rng& rng) { return p > 0 && rng.Uniform() < p; }

// The example with, each by chance, its orientation drawn at random or taken from another example,
// and each digit's angles taken from another example.
PoseCoefficients MixExamples(const PoseGeneratorOptions& options, const PoseCoefficients& example, Rng& rng) {
  PoseCoefficients mixed = example;
  const auto other = [&]() -> const PoseCoefficients& {
    return options.example_poses[rng.UniformIndex(options.example_poses.size())];
  };
  if (Chance(options.example_random_orientation_probability, rng)) {
    mixed.segment<3>(coeff::kOrientationX) = RandomOrientation(options, rng);
  } else if (Chance(options.example_orientation_mix_probability, rng)) {
    mixed.segment<3>(coeff::kOrientationX) = other().segment<3>(coeff::kOrientationX);
  }
  if (Chance(options.example_digit_mix_probability, rng)) {
    const PoseCoefficients& donor = other();
    for (int i = coeff::kThumbTheta; i <= coeff::kThumbK2Phi; ++i) mixed[i] = donor[i];
    mixed[coeff::kThumbTwist] = donor[coeff::kThumbTwist];
  }
  for (int f = 0; f < coeff::kFingerCount; ++f) {
    if (!Chance(options.example_digit_mix_probability, rng)) continue;
    const PoseCoefficients& donor = other();
    for (int i = coeff::FingerRootTheta(f); i <= coeff::FingerKnuckleEnd(f); ++i) mixed[i] = donor[i];
    mixed[coeff::FingerTwist(f)] = donor[coeff::FingerTwist(f)];
  }
  return mixed;
}

// An example pose (mixed with others, see MixExamples) moved a little: position, orientation
// (about a random axis) and every angle.
PoseCoefficients DrawAroundExample(const PoseGeneratorOptions& options, const PoseCoefficients& first_example, Rng& rng) {
  const PoseCoefficients example = MixExamples(options, first_example, rng);
  PoseCoefficients pose = example;
  for (int i = coeff::kPositionX; i < coeff::kPositionX + 3; ++i) pose[i] += rng.Normal(0, options.example_position_spread_mm);
  Eigen::Vector3d axis = RandomDirection(rng);
  axis.normalize();
  const Eigen::Vector3d rotation = example.segment<3>(coeff::kOrientationX);
  const Eigen::AngleAxisd start = rotation.norm() > 0 ? Eigen::AngleAxisd(rotation.norm(), rotation.normalized())
                                                      : Eigen::AngleAxisd(0, Eigen::Vector3d::UnitX());
  const Eigen::AngleAxisd moved(Eigen::AngleAxisd(rng.Normal(0, options.example_rotation_spread), axis) * start);
  pose.segment<3>(coeff::kOrientationX) = moved.angle() * moved.axis();
  for (int i = coeff::kWristTheta; i < kPoseCoefficientCount; ++i) {
    const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(i)];
    pose[i] = std::clamp(example[i] + rng.Normal(0, options.example_angle_spread * (info.upper - info.lower)), info.lower, info.upper);
  }
  return pose;
}

// Where a sequence's frames fall between two keyframes: smoothstep, zero velocity at keyframes.
double EasedStep(int step, int interval) {
  const double t = static_cast<double>(step) / interval;
  return t * t * (3 - 2 * t);
}

// The largest overlap of the frames eased from one keyframe towards the next (the next one included).
double LargestOverlapOnTheWay(const PoseGeneratorOptions& options, const PoseCoefficients& from, const PoseCoefficients& to) {
  double largest = 0;
  for (int step = 1; step <= options.keyframe_interval; ++step) {
    const double eased = EasedStep(step, options.keyframe_interval);
    largest = std::max(largest, options.sphere_overlap(from + eased * (to - from)));
  }
  return largest;
}

// RandomHandPose with example poses: an example drawn, then moved; moved again (bounded tries) while
// the forearm or position check rejects the draw or its fingers overlap. The first draw that passes
// is kept, else the least overlapping of those placed, else of all.
PoseCoefficients RandomPoseAroundExamples(const PoseGeneratorOptions& options, Rng& rng) {
  const PoseCoefficients& example = options.example_poses[rng.UniformIndex(options.example_poses.size())];
  constexpr int kTries = 50;
  PoseCoefficients best = example;
  double least = std::numeric_limits<double>::infinity();
  bool best_placed = false;
  for (int attempt = 0; attempt < kTries; ++attempt) {
    const PoseCoefficients candidate = DrawAroundExample(options, example, rng);
    const bool placed =
        (!options.forearm_direction ||
         -options.forearm_direction(candidate).normalized().z() <= options.max_forearm_towards_camera) &&
        (!options.position_allowed || options.position_allowed(candidate.segment<3>(coeff::kPositionX)));
    const double overlap = ChecksOverlap(options) ? options.sphere_overlap(candidate) : 0;
    if ((placed && !best_placed) || (placed == best_placed && overlap < least)) {
      best = candidate;
      least = overlap;
      best_placed = placed;
    }
    if (placed && (!ChecksOverlap(options) || overlap <= options.max_sphere_overlap_mm)) break;
  }
  return best;
}

}  // namespace

PoseCoefficients RandomHandPose(const PoseGeneratorOptions& options, const CameraIntrinsics& camera, Rng& rng) {
  options.Check();
  if (!options.example_poses.empty()) return RandomPoseAroundExamples(options, rng);
  PoseCoefficients pose = PoseCoefficients::Zero();
  constexpr int kJointAngleTries = 50;
  DrawJointAngles(options, rng, pose);
  if (ChecksOverlap(options)) {
    double least = options.sphere_overlap(pose);
    PoseCoefficients candidate = pose;
    for (int attempt = 1; attempt < kJointAngleTries && least > options.max_sphere_overlap_mm; ++attempt) {
      DrawJointAngles(options, rng, candidate);
      const double overlap = options.sphere_overlap(candidate);
      if (overlap < least) {
        least = overlap;
        pose = candidate;
      }
    }
  }
  // Orientation: a random axis, an angle up to max_rotation (drawn again while the forearm would
  // point at the camera; a bounded number of tries keeps the stream's length bounded).
  constexpr int kOrientationTries = 20;
  for (int attempt = 0; attempt < kOrientationTries; ++attempt) {
    pose.segment<3>(coeff::kOrientationX) = RandomOrientation(options, rng);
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
  // The next keyframe: drawn again (bounded tries, the least overlapping kept) while the motion
  // towards it passes fingers through each other.
  const auto next_keyframe = [&](const PoseCoefficients& from) {
    PoseCoefficients to = RandomHandPose(options, camera, rng);
    if (!ChecksOverlap(options)) return to;
    constexpr int kKeyframeTries = 20;
    double least = LargestOverlapOnTheWay(options, from, to);
    for (int attempt = 1; attempt < kKeyframeTries && least > options.max_sphere_overlap_mm; ++attempt) {
      const PoseCoefficients candidate = RandomHandPose(options, camera, rng);
      const double overlap = LargestOverlapOnTheWay(options, from, candidate);
      if (overlap < least) {
        least = overlap;
        to = candidate;
      }
    }
    return to;
  };
  PoseCoefficients from = RandomHandPose(options, camera, rng);
  PoseCoefficients to = next_keyframe(from);
  for (int f = 0; f < frames; ++f) {
    const int step = f % options.keyframe_interval;
    if (f > 0 && step == 0) {
      from = to;
      to = next_keyframe(from);
    }
    poses.push_back(from + EasedStep(step, options.keyframe_interval) * (to - from));
  }
  return poses;
}

}  // namespace handpose
