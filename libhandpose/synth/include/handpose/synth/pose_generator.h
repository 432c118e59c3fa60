// Hand poses for synthetic data: independent poses (for training) or smooth motion (for fitting),
// inside the coefficient bounds, through and between named poses (LibHand's fist, ok, pointing, ...),
// placed at 300-1,500 mm in front of the camera and mostly inside its view.
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "handpose/core/camera.h"
#include "handpose/core/random.h"
#include "handpose/model/pose_coefficients.h"

namespace handpose {

struct PoseGeneratorOptions {
  // Hand distance from the camera (mm).
  double min_depth_mm = 300;
  double max_depth_mm = 1500;
  // Largest rotation (radians) away from the palm-to-camera rest orientation.
  double max_rotation = 1.4;
  // Probability that a pose starts from one of the named poses (otherwise from a uniform draw).
  double named_pose_probability = 0.5;
  // Deviation of the angles around the pose they start from, as a fraction of each range.
  double angle_spread = 0.15;
  // Probability that a pose is placed at the image border, partly out of view.
  double partly_out_of_view_probability = 0.1;
  // Sequences: frames between keyframes (motion eases in and out between them).
  int keyframe_interval = 24;
  // Joint angles of named poses (positions and orientations are ignored).
  std::vector<PoseCoefficients> named_poses;
  // The forearm's direction (away from the hand, camera frame) of a pose; when set, orientations
  // whose forearm points towards the camera by more than max_forearm_towards_camera (the cosine
  // with -z) are drawn again: people rarely hold a hand behind their own forearm, and such frames
  // hide the hand from the camera.
  std::function<Eigen::Vector3d(const PoseCoefficients&)> forearm_direction;
  double max_forearm_towards_camera = 0.4;
  // Where set, a hand position (camera 1's frame, mm) it rejects is drawn again: a multi-camera
  // capture keeps the hand where every camera sees it, as the paper's rig of three sensors around
  // the user did. Poses of a sequence are eased between keyframes, so a convex volume (an
  // intersection of view frusta) holds the whole motion.
  std::function<bool(const Eigen::Vector3d&)> position_allowed;
  // Where set, the sphere overlap P(C) of a pose (mm, the fit's interpenetration term unweighted);
  // joint angles overlapping more than max_sphere_overlap_mm are drawn again, and so is a sequence's
  // next keyframe while the motion towards it passes more: fingers do not pass through each other,
  // and uniform draws of the angles often would (synthetic sequences averaged 5-23 mm a frame without
  // the check, and the fit, which penalises overlap, was pushed off such truth). Bounded tries keep
  // the random stream bounded; the least overlapping draw is kept. Negative: not checked.
  std::function<double(const PoseCoefficients&)> sphere_overlap;
  double max_sphere_overlap_mm = 3;
  // Where set, every pose starts from one of these whole poses (camera 1's frame, picked uniformly)
  // instead of a random place, orientation and angles: poses fitted to labelled captures
  // (fit-keypoints, fit-dataset), so that synthetic frames follow their distribution. The example's
  // position moves by a normal of example_position_spread_mm on each axis, its orientation by a
  // rotation about a random axis through a normal angle of example_rotation_spread (rad), each of
  // its angles by a normal of example_angle_spread of the angle's range. The depth range,
  // angle_spread and the named poses are then not used (max_rotation only by the random orientations
  // below); the overlap, forearm and position checks are.
  std::vector<PoseCoefficients> example_poses;
  double example_position_spread_mm = 30;
  double example_rotation_spread = 0.15;
  double example_angle_spread = 0.05;
  // Captures tie each finger configuration to the few orientations it was recorded in, and each
  // finger's bend to the others' (NYU's poses 1-1000 lie a median 23 mm from 1001-2000). Mixing
  // examples before the spreads decouples them, so the network sees captured articulations from
  // every captured viewpoint: with example_orientation_mix_probability the orientation is that of
  // another example (drawn uniformly), and with example_digit_mix_probability, for each of the five
  // digits independently, its angles and twist are another example's. The position and wrist stay
  // the first example's. With example_random_orientation_probability the orientation is drawn
  // instead as without examples (a random axis, an angle up to max_rotation): captured articulations
  // seen from viewpoints no capture has (NYU's fits 1001-2000 leave upright backs of the hand 0.6-1.2
  // rad from any of theirs, and the network mirrored such views of NYU's frames 1-1000). 0 (the
  // default) draws no extra random numbers.
  double example_orientation_mix_probability = 0;
  double example_digit_mix_probability = 0;
  double example_random_orientation_probability = 0;

  void Check() const;
};

// One pose drawn independently.
PoseCoefficients RandomHandPose(const PoseGeneratorOptions& options, const CameraIntrinsics& camera, Rng& rng);

// `frames` poses of smooth motion: keyframes drawn by RandomHandPose, eased between.
std::vector<PoseCoefficients> RandomHandMotion(const PoseGeneratorOptions& options, const CameraIntrinsics& camera,
                                               int frames, Rng& rng);

}  // namespace handpose
