// The IK of a whole sequence of frames: the per-user scale estimated over the first frames (LM fits of
// all 42 coefficients with a free scale, their median) and then fixed; each frame solved by IkSolver
// from the previous frame's pose (temporal start, the paper) or from a rigid alignment of the rest
// pose (independent frames); optionally the coefficients smoothed by a constant-velocity Kalman filter
// (the next frame still starts from the unfiltered pose). Frames run in order; the swarm of a frame is
// scored in parallel, so results do not depend on the thread count.
#pragma once

#include <vector>

#include "handpose/core/progress.h"
#include "handpose/ik/constant_velocity_filter.h"
#include "handpose/ik/ik_solver.h"

namespace handpose {

struct IkSequenceOptions {
  IkSolverOptions solver;
  // Start each frame from the previous frame's result (the first frame, and every frame when false,
  // from InitialIkPose).
  bool temporal_start = true;
  // Estimate the per-user scale over the first scale_frames frames (>= 1); otherwise use `scale`.
  bool estimate_scale = true;
  int scale_frames = 20;
  double scale = 1.0;
  // The scale fits (fit_scale and reduced are set by the sequence; min/max_scale bound the estimate).
  IkLevenbergMarquardtOptions scale_fit;
  // Smooth the coefficients with a constant-velocity Kalman filter.
  bool filter = false;
  ConstantVelocityFilterOptions filter_options;

  void Check() const;
};

struct IkSequenceResult {
  double scale = 1.0;
  std::vector<IkResult> frames;
};

// The median scale of LM fits with a free scale to the first options.scale_frames frames.
double EstimateIkScale(const IkObjective& objective, const std::vector<std::vector<IkTarget>>& frames,
                       const IkSequenceOptions& options);

// Throws Error naming the frame (1-based) of a frame with fewer than three targets.
IkSequenceResult SolveIkSequence(const IkObjective& objective, const std::vector<std::vector<IkTarget>>& frames,
                                 const IkSequenceOptions& options = {}, const ProgressCallback& progress = {});

}  // namespace handpose
