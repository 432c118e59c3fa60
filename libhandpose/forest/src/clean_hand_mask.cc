#include "handpose/forest/clean_hand_mask.h"

#include <opencv2/imgproc.hpp>

#include "handpose/core/depth_image.h"
#include "handpose/core/error.h"
#include "handpose/forest/flood_fill_depth.h"
#include "handpose/forest/keep_largest_blobs.h"
#include "handpose/forest/median_filter_mask.h"

namespace handpose {

void HandMaskOptions::Check() const {
  CheckInput(threshold > 0 && threshold < 1, "HandMaskOptions", "threshold must lie in (0, 1)");
  CheckInput(median_size >= 1 && median_size <= 255 && median_size % 2 == 1, "HandMaskOptions",
             "median_size must be odd and in [1, 255]");
  CheckInput(max_blobs >= 1 && min_blob_pixels >= 0, "HandMaskOptions", "max_blobs must be >= 1, min_blob_pixels >= 0");
  CheckInput(flood_depth_step_mm >= 0 && flood_threshold >= 0 && flood_threshold <= threshold, "HandMaskOptions",
             "the flood fill needs a step >= 0 and a threshold in [0, threshold]");
  CheckInput(flood_max_steps >= -1, "HandMaskOptions", "flood_max_steps must be >= -1 (-1: unbounded)");
}

cv::Mat CleanHandMask(const cv::Mat& probability, const cv::Mat& depth, const HandMaskOptions& options) {
  options.Check();
  CheckDepthImage(depth, "CleanHandMask");
  CheckInput(probability.type() == CV_32FC1 && probability.size() == depth.size(), "CleanHandMask",
             "probability must be CV_32FC1 of the depth's size");
  cv::Mat mask = (probability > options.threshold) & (depth > 0);
  if (options.median_size > 1) mask = MedianFilterMask(mask, options.median_size);

  // The largest blobs, then the depth-sensitive flood fill from them into pixels of moderate P(hand).
  const cv::Mat kept = KeepLargestBlobs(mask, options.max_blobs, options.min_blob_pixels);
  return FloodFillDepth(kept, depth, probability >= options.flood_threshold, options.flood_depth_step_mm,
                        options.flood_max_steps);
}

}  // namespace handpose
