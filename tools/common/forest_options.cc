#include "common/forest_options.h"

#include "common/option_checks.h"

namespace handpose {

void AddForestInferenceOptions(CLI::App& app, ForestInferenceOptions& options) {
  app.add_option("--stride", options.stride, "Forest: classify every n-th pixel and upsample")
      ->check(Count(1, 16))
      ->capture_default_str();
  app.add_option("--early-exit-trees", options.early_exit_trees,
                 "Forest: stop at a pixel once this many trees all call it clear background (0: all trees)")
      ->check(Count(0, 1000))
      ->capture_default_str();
  app.add_option("--early-exit-probability", options.early_exit_probability,
                 "Forest: P(hand) at or below which a tree calls a pixel clear background")
      ->check(FiniteRange(0, 0.5, RangeEnd::kClosed, RangeEnd::kOpen))
      ->capture_default_str();
  app.add_flag("--refine-boundaries", options.refine_boundaries,
               "Forest: at a stride, sample the blocks on the hand's boundary again at --refine-stride");
  app.add_option("--refine-stride", options.refine_stride, "Forest: stride within refined blocks")
      ->check(Count(1, 16))
      ->capture_default_str();
  app.add_option("--offset-scale", options.offset_scale,
                 "Forest: multiply the features' offsets by this (the camera's focal length over NYU's; track and "
                 "segment set it from --camera unless given)")
      ->check(FinitePositive());
}

void AddHandMaskOptions(CLI::App& app, HandMaskOptions& options) {
  app.add_option("--threshold", options.threshold, "Mask clean-up: P(hand) above which a pixel is hand")
      ->check(FiniteRange(0, 1, RangeEnd::kOpen, RangeEnd::kOpen))
      ->capture_default_str();
  app.add_option("--median", options.median_size, "Mask clean-up: median filter aperture (odd, 1: none)")
      ->check(Count(1, 255))
      ->capture_default_str();
  app.add_option("--flood-threshold", options.flood_threshold,
                 "Mask clean-up: least P(hand) of a pixel the flood fill may join")
      ->check(FiniteRange(0, 1))
      ->capture_default_str();
  app.add_option("--flood-step", options.flood_depth_step_mm,
                 "Mask clean-up: largest depth step (mm) the flood fill crosses")
      ->check(FiniteNonNegative())
      ->capture_default_str();
  app.add_option("--flood-max-steps", options.flood_max_steps,
                 "Mask clean-up: farthest (pixels) the flood fill grows from the kept blob (-1: unbounded)")
      ->check(CountOrMinusOne(0, 100000))
      ->capture_default_str();
  app.add_option("--join-max-steps", options.join_max_steps,
                 "Mask clean-up: confident blobs this close (pixels, by the flood fill's rule) to the kept blob "
                 "join it (0: none, -1: any distance)")
      ->check(CountOrMinusOne(0, 100000))
      ->capture_default_str();
}

}  // namespace handpose
