// Estimates a user's hand shape (hand_shape.h: the scale, the five finger lengths, the thickness)
// from depth frames of that user, jointly with the frames' poses, as Taylor et al. (2014) calibrate a
// user's model from a depth sequence: the poses and the shape in turn, the shape shared by every
// frame. The energy of a shape s over K frames is
//     E(s) = sum_k F_k(pose_k(s); s) + prior_weight * K * sum_i ((s_i - start_i) / sigma_i)^2,
// F_k the fitting objective of frame k (fit_objective.h) drawn with shape s, pose_k(s) the frame's
// pose moved to s by inverse kinematics (its keypoints kept where the fit put them: the depth holds
// a hand's keypoints, not its angles). The prior keeps what the frames cannot tell (a finger curled
// in all of them) near the start. Rounds of
//   - a scale search: E at a few scales around the current one, each frame's global pose refitted,
//     the best refined by a parabola;
//   - a pose step: each frame refitted by a short FitFrame from its pose, with the new scale;
// then a shape step: Nelder-Mead over the whole shape with the poses moved by inverse kinematics.
// Poses fitted with one shape favour it, so a round moves the scale only part of the way to the
// truth (on synthetic sequences about half, and more rounds add little): fit-dataset decides the
// scale before, from fits that share a start (FitDatasetOptions::scale_search).
// Frames that show a spread of poses tell the shape best (ChooseCalibrationFrames): an open finger
// its length, a turned hand its thickness. Deterministic: the pose step's swarms are seeded by
// options.pose_step.swarm.seed and the frame's index.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "handpose/fit/fit_frame.h"
#include "handpose/fit/fit_objective.h"
#include "handpose/model/hand_shape.h"
#include "handpose/optim/nelder_mead.h"

namespace handpose {

struct HandShapeCalibrationOptions {
  // Rounds of a scale search and a pose step before the shape step (0: none).
  int rounds = 1;
  // The scale search: the current scale times 1 + each step (in increasing order; empty: no
  // search), every frame's global pose refitted by Nelder-Mead with global_refit_evaluations poses;
  // each later round's steps are scale_step_shrink times the last's.
  std::vector<double> scale_steps = {-0.1, -0.05, 0, 0.05, 0.1};
  double scale_step_shrink = 0.6;
  std::int64_t global_refit_evaluations = 150;
  // Levenberg-Marquardt iterations that move a pose to a new shape (its keypoints kept).
  int inverse_kinematics_iterations = 20;
  // After the rounds, the shape step: Nelder-Mead over every estimated part of the shape with this
  // many points (each draws every frame once; 0: none, the scale search alone).
  int shape_evaluations = 80;
  // Refit the poses after the shape step too (they are then the calibration's best poses).
  bool pose_after_last = false;
  // The estimate's bounds: scale within [min_scale, max_scale], each finger length factor within
  // 1 +- finger_length_range, the thickness offset within +- max_thickness_mm.
  double min_scale = 0.6;
  double max_scale = 1.6;
  double finger_length_range = 0.2;
  double max_thickness_mm = 6;
  // The prior's widths (its centre is the start shape).
  double scale_sigma = 0.15;
  double finger_length_sigma = 0.06;
  double thickness_sigma_mm = 2;
  // The prior's weight a frame (F of a frame is a mean error in mm a hand pixel, ~3 at a good fit).
  double prior_weight = 0.01;
  // What is estimated; the rest keeps the start's values.
  bool estimate_finger_lengths = true;
  bool estimate_thickness = true;
  // The pose step's fit of each frame (short: it starts from the frame's pose).
  FitFrameOptions pose_step;

  HandShapeCalibrationOptions();
  void Check() const;
};

// A frame of the user: its depth and hand mask per camera (as FitObjective::SetFrame takes them) and
// its pose as fitted so far.
struct CalibrationFrame {
  std::vector<cv::Mat> depth;
  std::vector<cv::Mat> masks;
  PoseCoefficients pose = PoseCoefficients::Zero();
};

struct HandShapeCalibrationResult {
  HandShape shape;
  // Each frame's pose, as the last pose step left it.
  std::vector<PoseCoefficients> poses;
  // E before the first and after the last shape step (the data terms and the prior).
  double start_value = 0;
  double value = 0;
  std::int64_t evaluations = 0;  // poses scored, both steps
  double seconds = 0;
};

// objective holds the user's cameras and the base model; it is left with the estimated shape and
// the last frame set.
HandShapeCalibrationResult CalibrateHandShape(FitObjective& objective, const std::vector<CalibrationFrame>& frames,
                                              const HandShape& start, const HandShapeCalibrationOptions& options = {});

// count indices of poses (or all of them, when fewer) that spread over the poses: farthest-point
// sampling over the orientation and the joint angles, each angle measured in its range, from the
// first pose on. In increasing order.
std::vector<int> ChooseCalibrationFrames(const std::vector<PoseCoefficients>& poses, int count);

}  // namespace handpose
