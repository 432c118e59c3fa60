// Fits the hand model's coefficients (and optionally the per-user scale) to 3D keypoint targets by
// Levenberg-Marquardt (Ceres, automatic derivatives through the rig): the least-squares distance
// between posed keypoints and targets, with the joint angles held inside their bounds. The start is
// the given pose, or, when none is given, the rest pose aligned rigidly (Horn/Kabsch) to the palm
// targets. This checks that the kinematics match a dataset, initialises sequences and is the local
// solver the IK stage compares its swarm with.
#pragma once

#include <optional>
#include <vector>

#include "handpose/model/hand_model.h"

namespace handpose {

struct KeypointFitOptions {
  // Whether to estimate the per-user scale as well (otherwise it stays at `scale`).
  bool fit_scale = false;
  double scale = 1.0;
  // Bounds of the scale when it is fitted.
  double min_scale = 0.6;
  double max_scale = 1.5;
  // Solver budget.
  int max_iterations = 200;
  // Fit the 23-DOF reduction (reduced_pose.h) instead of all 42 coefficients; the removed ones keep
  // the start's values.
  bool reduced = false;
  // Hold the angles inside [C_min, C_max] (the Phi bounds) as hard bounds.
  bool bound_angles = true;

  void Check() const;
};

struct KeypointTarget {
  int keypoint = 0;              // index into HandModel::keypoints()
  Eigen::Vector3d position;      // camera frame, mm
};

struct KeypointFit {
  PoseCoefficients coefficients;
  double scale = 1.0;
  // Root mean square and mean Euclidean distance of the fitted keypoints to their targets (mm).
  double rms_error_mm = 0;
  double mean_error_mm = 0;
  int iterations = 0;
};

// Rigid alignment of the rest pose to the targets of the palm keypoints (and of any others given),
// as coefficients: position and orientation set, angles zero.
PoseCoefficients AlignRestPose(const HandModel& model, const std::vector<KeypointTarget>& targets, double scale);

KeypointFit FitKeypoints(const HandModel& model, const std::vector<KeypointTarget>& targets,
                         const std::optional<PoseCoefficients>& start, const KeypointFitOptions& options = {});

}  // namespace handpose
