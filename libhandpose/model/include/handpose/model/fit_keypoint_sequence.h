// Fits the hand model to keypoint targets of a whole sequence (e.g. the NYU labels): estimates the
// per-user scale once on a sample of frames, then fits every frame with that scale fixed, each frame
// starting from the previous frame's result (and from a fresh rigid alignment when that start fits
// badly). Frames are processed in fixed blocks in parallel, each block starting cold, so the result
// does not depend on the number of threads.
#pragma once

#include <vector>

#include "handpose/core/parallel_for.h"
#include "handpose/core/progress.h"
#include "handpose/model/fit_keypoints.h"

namespace handpose {

struct KeypointSequenceFitOptions {
  // Per-frame solver settings (fit_scale is ignored: the sequence decides the scale).
  KeypointFitOptions frame;
  // Estimate the per-user scale (median of per-frame fits on up to scale_sample_frames frames spread
  // over the sequence); otherwise use frame.scale.
  bool estimate_scale = true;
  int scale_sample_frames = 50;
  // A warm start whose mean error exceeds this (mm) is retried from a rigid alignment.
  double restart_error_mm = 3.0;
  // Frames a parallel block holds (fixed, so results do not depend on the thread count).
  int block_frames = 50;
  ParallelOptions parallel;

  void Check() const;
};

struct KeypointSequenceFit {
  double scale = 1.0;
  std::vector<KeypointFit> frames;
  // Mean over frames of the per-frame mean keypoint error (mm), and its largest value.
  double mean_error_mm = 0;
  double max_frame_error_mm = 0;
};

KeypointSequenceFit FitKeypointSequence(const HandModel& model, const std::vector<std::vector<KeypointTarget>>& frames,
                                        const KeypointSequenceFitOptions& options = {},
                                        const ProgressCallback& progress = {});

}  // namespace handpose
