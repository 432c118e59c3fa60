// The IK of a whole sequence of frames: the per-user scale estimated over the first frames (LM fits of
// all 42 coefficients with a free scale, their median) and then fixed, for each person where the
// person changes (find_person_scales.h); each frame solved by IkSolver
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

// A person's first frame (0-based) and hand scale.
struct PersonScale {
  int first_frame = 0;
  double scale = 1.0;
};

// Where the person changes (find_person_scales.h).
struct PersonChangeOptions {
  // Every sample_step-th frame's free-scale fit is a sample of the hand's size. >= 1.
  int sample_step = 10;
  // A change needs the two sides' median scales this share apart (> 0) and each side this many
  // frames (>= 1); at most max_people people (>= 1; 1: never a change).
  double min_scale_change = 0.04;
  int min_person_frames = 200;
  int max_people = 8;

  void Check() const;
};

struct IkSequenceOptions {
  IkSolverOptions solver;
  // Start each frame from the previous frame's result (the first frame, and every frame when false,
  // from InitialIkPose).
  bool temporal_start = true;
  // Estimate the per-user scale over the first scale_frames frames (>= 1); otherwise use `scale`.
  bool estimate_scale = true;
  int scale_frames = 20;
  double scale = 1.0;
  // With estimate_scale: a scale for each person, found where the hand's size changes.
  bool per_person_scale = true;
  PersonChangeOptions people;
  // The scale fits (fit_scale and reduced are set by the sequence; min/max_scale bound the estimate).
  IkLevenbergMarquardtOptions scale_fit;
  // Smooth the coefficients with a constant-velocity Kalman filter.
  bool filter = false;
  ConstantVelocityFilterOptions filter_options;

  void Check() const;
};

struct IkSequenceResult {
  // The first person's scale, and every person's (one without per_person_scale).
  double scale = 1.0;
  std::vector<PersonScale> people;
  std::vector<IkResult> frames;
};

// One frame's LM fit of all 42 coefficients with a free scale, from a rigid alignment of the rest
// pose (options.scale_fit; at options.scale to begin): its scale.
double FitFreeIkScale(const IkObjective& objective, const std::vector<IkTarget>& targets,
                      const IkSequenceOptions& options);

// The median scale of FitFreeIkScale over the first options.scale_frames frames.
double EstimateIkScale(const IkObjective& objective, const std::vector<std::vector<IkTarget>>& frames,
                       const IkSequenceOptions& options);

// Throws Error naming the frame (1-based) of a frame with fewer than three targets.
IkSequenceResult SolveIkSequence(const IkObjective& objective, const std::vector<std::vector<IkTarget>>& frames,
                                 const IkSequenceOptions& options = {}, const ProgressCallback& progress = {});

}  // namespace handpose
