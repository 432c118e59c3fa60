// Keypoint accuracy as the NYU hand pose literature reports it: over the 14 evaluation joints, the mean
// 3D error (mm), the error of each joint, the success-rate curve (fraction of frames whose worst joint
// is within t mm, t = 0..80), and the mean 2D error (px) — the only figure for predictions without
// depth, such as the paper's test_predictions.mat. Ground truth and predictions are (u, v, d); 3D
// errors convert both to xyz through the camera (NYU: fx 588.03, |fy| 587.07, cx 320, cy 240).
#pragma once

#include <utility>
#include <vector>

#include "handpose/core/camera.h"
#include "handpose/core/joint_frames.h"

namespace handpose {

struct JointErrorOptions {
  // Largest threshold of the success-rate curve in mm (3D) and in px (UV-only predictions).
  double max_threshold_mm = 80;
  double max_threshold_px = 40;
  // Step between thresholds of the curve, in the curve's unit.
  double threshold_step = 1;

  void Check() const;
};

struct JointErrors {
  int frames = 0;
  // Frames without a prediction (rows of NaN, e.g. no hand found): counted as failures in the success
  // rate, left out of the mean errors.
  int missing_frames = 0;
  // Whether the predictions had depth, so that the 3D figures below are filled in.
  bool has_depth = false;
  double mean_error_mm = 0;
  std::vector<double> per_joint_mm;
  double mean_error_px = 0;
  std::vector<double> per_joint_px;
  // The depth part of the 3D error (when has_depth): mean |d_predicted - d_true| over the joints and
  // frames, and its signed mean (positive: predictions too far). Splits a 3D error into what the
  // image position and what the depth contribute.
  double mean_depth_error_mm = 0;
  double mean_depth_bias_mm = 0;
  // Mean over the joints of each frame: mm (has_depth only) and px; NaN for a missing frame.
  std::vector<double> per_frame_mm;
  std::vector<double> per_frame_px;
  // (threshold, fraction of frames whose worst joint error is <= threshold), in mm when has_depth,
  // otherwise in px.
  std::vector<std::pair<double, double>> success_rate;

  // Fraction of frames at threshold t (the curve's value at the largest threshold <= t).
  double SuccessAt(double threshold) const;
};

// Compares predictions with the truth frame by frame; a predicted frame of NaN only is a missing one. Both must have the same number of joints a frame;
// predictions may have more frames than the truth (the paper's file covers all 8,252 test frames while a
// label file may cover fewer): the first truth.size() are compared. Throws Error on fewer frames,
// mismatched joints or a non-positive truth depth (3D only).
JointErrors EvaluateJoints(const JointFrames& truth_uvd, const JointFrames& predicted_uvd, bool predictions_have_depth,
                           const CameraIntrinsics& camera, const JointErrorOptions& options = {});

}  // namespace handpose
