#include "handpose/forest/clean_hand_mask.h"

#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "handpose/core/depth_image.h"
#include "handpose/core/error.h"
#include "handpose/forest/flood_fill_depth.h"
#include "handpose/forest/keep_largest_blobs.h"
#include "handpose/forest/median_filter_mask.h"

namespace handpose {
namespace {

// The 8-connected blobs of `mask` that have a pixel in `touched`, whole.
cv::Mat BlobsTouching(const cv::Mat& mask, const cv::Mat& touched) {
  cv::Mat labels;
  const int count = cv::connectedComponents(mask, labels, 8, CV_32S);
  std::vector<std::uint8_t> joins(count, 0);
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) {
      if (touched.at<std::uint8_t>(v, u)) joins[labels.at<int>(v, u)] = 1;
    }
  }
  joins[0] = 0;  // the background
  cv::Mat blobs(mask.size(), CV_8UC1);
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) blobs.at<std::uint8_t>(v, u) = joins[labels.at<int>(v, u)] ? 255 : 0;
  }
  return blobs;
}

}  // namespace

void HandMaskOptions::Check() const {
  CheckInput(threshold > 0 && threshold < 1, "HandMaskOptions", "threshold must lie in (0, 1)");
  CheckInput(median_size >= 1 && median_size <= 255 && median_size % 2 == 1, "HandMaskOptions",
             "median_size must be odd and in [1, 255]");
  CheckInput(max_blobs >= 1 && min_blob_pixels >= 0, "HandMaskOptions", "max_blobs must be >= 1, min_blob_pixels >= 0");
  CheckInput(flood_depth_step_mm >= 0 && flood_threshold >= 0 && flood_threshold <= threshold, "HandMaskOptions",
             "the flood fill needs a step >= 0 and a threshold in [0, threshold]");
  CheckInput(flood_max_steps >= -1, "HandMaskOptions", "flood_max_steps must be >= -1 (-1: unbounded)");
  CheckInput(join_max_steps >= -1, "HandMaskOptions", "join_max_steps must be >= -1 (-1: unbounded)");
}

cv::Mat CleanHandMask(const cv::Mat& probability, const cv::Mat& depth, const HandMaskOptions& options) {
  options.Check();
  CheckDepthImage(depth, "CleanHandMask");
  CheckInput(probability.type() == CV_32FC1 && probability.size() == depth.size(), "CleanHandMask",
             "probability must be CV_32FC1 of the depth's size");
  cv::Mat mask = (probability > options.threshold) & (depth > 0);
  if (options.median_size > 1) mask = MedianFilterMask(mask, options.median_size);

  // The largest blobs, the confident blobs linked to them, then the depth-sensitive flood fill from
  // them into pixels of moderate P(hand).
  const cv::Mat moderate = probability >= options.flood_threshold;
  cv::Mat kept = KeepLargestBlobs(mask, options.max_blobs, options.min_blob_pixels);
  if (options.join_max_steps != 0) {
    const cv::Mat linked = FloodFillDepth(kept, depth, moderate, options.flood_depth_step_mm, options.join_max_steps);
    // Usually no other blob lies within reach; then the connected components are not needed.
    const cv::Mat touched = linked & mask & ~kept;
    if (cv::countNonZero(touched) > 0) kept |= BlobsTouching(mask, touched);
  }
  return FloodFillDepth(kept, depth, moderate, options.flood_depth_step_mm, options.flood_max_steps);
}

}  // namespace handpose
