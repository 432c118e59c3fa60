#include "handpose/model/fit_keypoint_sequence.h"

#include <algorithm>
#include <atomic>
#include <mutex>

#include "handpose/core/error.h"

namespace handpose {

void KeypointSequenceFitOptions::Check() const {
  frame.Check();
  CheckInput(scale_sample_frames > 0, "KeypointSequenceFitOptions", "scale_sample_frames must be positive");
  CheckInput(block_frames > 0, "KeypointSequenceFitOptions", "block_frames must be positive");
  CheckInput(restart_error_mm > 0, "KeypointSequenceFitOptions", "restart_error_mm must be positive");
  parallel.Check();
}

KeypointSequenceFit FitKeypointSequence(const HandModel& model, const std::vector<std::vector<KeypointTarget>>& frames,
                                        const KeypointSequenceFitOptions& options, const ProgressCallback& progress) {
  options.Check();
  CheckInput(!frames.empty(), "FitKeypointSequence", "no frames");
  KeypointSequenceFit result;
  result.scale = options.frame.scale;

  if (options.estimate_scale) {
    // Full 42-DOF fits with a free scale on frames spread evenly over the sequence.
    const int samples = std::min<int>(options.scale_sample_frames, static_cast<int>(frames.size()));
    std::vector<double> scales(static_cast<std::size_t>(samples));
    KeypointFitOptions sample_options = options.frame;
    sample_options.fit_scale = true;
    sample_options.reduced = false;
    ParallelFor(
        0, samples,
        [&](std::int64_t begin, std::int64_t end) {
          for (std::int64_t s = begin; s < end; ++s) {
            const std::size_t f = static_cast<std::size_t>(s) * frames.size() / static_cast<std::size_t>(samples);
            scales[static_cast<std::size_t>(s)] = FitKeypoints(model, frames[f], std::nullopt, sample_options).scale;
          }
        },
        options.parallel);
    std::nth_element(scales.begin(), scales.begin() + samples / 2, scales.end());
    result.scale = scales[static_cast<std::size_t>(samples / 2)];
  }

  KeypointFitOptions frame_options = options.frame;
  frame_options.fit_scale = false;
  frame_options.scale = std::clamp(result.scale, frame_options.min_scale, frame_options.max_scale);
  result.frames.resize(frames.size());
  const auto block_count = static_cast<std::int64_t>((frames.size() + static_cast<std::size_t>(options.block_frames) - 1) /
                                                     static_cast<std::size_t>(options.block_frames));
  std::atomic<std::int64_t> done{0};
  std::mutex progress_mutex;
  ParallelFor(
      0, block_count,
      [&](std::int64_t first_block, std::int64_t last_block) {
        for (std::int64_t b = first_block; b < last_block; ++b) {
          const std::size_t begin = static_cast<std::size_t>(b) * static_cast<std::size_t>(options.block_frames);
          const std::size_t end = std::min(frames.size(), begin + static_cast<std::size_t>(options.block_frames));
          for (std::size_t f = begin; f < end; ++f) {
            std::optional<PoseCoefficients> start;
            if (f > begin) start = result.frames[f - 1].coefficients;
            KeypointFit fit = FitKeypoints(model, frames[f], start, frame_options);
            if (start && fit.mean_error_mm > options.restart_error_mm) {
              KeypointFit cold = FitKeypoints(model, frames[f], std::nullopt, frame_options);
              if (cold.mean_error_mm < fit.mean_error_mm) fit = cold;
            }
            result.frames[f] = fit;
            const std::int64_t finished = ++done;
            if (progress) {
              std::lock_guard lock(progress_mutex);
              progress(finished, static_cast<std::int64_t>(frames.size()));
            }
          }
        }
      },
      ParallelOptions{options.parallel.num_threads, 1});

  double sum = 0;
  for (const KeypointFit& fit : result.frames) {
    sum += fit.mean_error_mm;
    result.max_frame_error_mm = std::max(result.max_frame_error_mm, fit.mean_error_mm);
  }
  result.mean_error_mm = sum / static_cast<double>(result.frames.size());
  return result;
}

}  // namespace handpose
