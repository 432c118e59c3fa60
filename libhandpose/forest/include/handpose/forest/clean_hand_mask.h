// Turns the forest's per-pixel P(hand) into a clean hand mask, as the paper does: threshold, a median
// filter against isolated false positives, connected components keeping the largest blob(s), and a
// depth-sensitive flood fill that grows the kept blobs a few pixels into neighbouring pixels of
// continuous depth whose P(hand) is at least moderate (recovering the hand's borders that the
// threshold cut). Between the last two, optionally, the other confident blobs that a path of moderate
// P(hand) over continuous depth links to the kept ones join them: a thumb whose base the forest is
// unsure of is cut off from the palm by the threshold, and without this step it is dropped as a
// false-positive blob.
//
// HandMaskCleaner does it for a stream of frames without allocating: its buffers are kept from frame
// to frame, and one breadth-first fill serves both the joining and the final flood fill.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "handpose/forest/keep_largest_blobs.h"
#include "handpose/forest/median_filter_mask.h"

namespace handpose {

struct HandMaskOptions {
  // P(hand) above which a pixel with depth is hand.
  float threshold = 0.5f;
  // Median filter aperture (odd; 1 = none).
  int median_size = 5;
  // Blobs kept, largest first, and the smallest size a kept blob may have (pixels at 640x480).
  int max_blobs = 1;
  int min_blob_pixels = 150;
  // Flood fill: neighbours join when their depth differs by less than this (mm) and their P(hand) is
  // at least flood_threshold, up to flood_max_steps pixels (4-neighbour steps over the surface) from
  // the kept blobs (-1: unbounded). The bound lets the fill recover the hand's borders without running
  // up the forearm, whose P(hand) is moderate too; values tuned on a synthetic tuning set
  // (docs/results.md, "Hand segmentation forest").
  float flood_depth_step_mm = 10;
  float flood_threshold = 0.2f;
  int flood_max_steps = 40;
  // Confident blobs (8-connected P(hand) > threshold, after the median filter) join the kept blobs,
  // whole, when the flood fill's rule (flood_depth_step_mm, flood_threshold) links one of their pixels
  // to the kept blobs within this many 4-neighbour steps (0: none join; -1: unbounded). With it NYU
  // frame 1's thumb stays in the mask; synthetic error ratios fall by 0.0013 or less (docs/results.md,
  // "Hand segmentation forest").
  int join_max_steps = 20;

  void Check() const;
};

class HandMaskCleaner {
 public:
  // probability: CV_32FC1; depth: CV_16UC1 of the same size. Returns CV_8UC1, 255 = hand: the
  // cleaner's own buffer, valid until the next call. With a region (a tracker's expectation), the
  // kept blobs are the largest within it while any blob is (KeepLargestBlobs).
  const cv::Mat& Clean(const cv::Mat& probability, const cv::Mat& depth, const HandMaskOptions& options = {},
                       const BlobRegion* region = nullptr);

 private:
  // A pixel reached by the fill (flat index into the continuous buffers) and its 4-neighbour steps
  // from the nearest kept pixel.
  struct Reached {
    std::int32_t index;
    std::int32_t steps;
  };
  void ThresholdAndFilter(const cv::Mat& probability, const cv::Mat& depth, const HandMaskOptions& options);
  void FillFromKept(const cv::Mat& depth, const HandMaskOptions& options, int max_steps);
  bool JoinLinkedBlobs(int join_max_steps);

  cv::Mat depth_, probability_;  // continuous copies, only for inputs that are not continuous
  cv::Mat thresholded_, mask_, moderate_, kept_, reached_, result_;
  MedianFilterBuffers median_buffers_;
  BlobBuffers blob_buffers_;
  std::vector<Reached> fill_;
  std::vector<std::int32_t> blob_queue_;
};

// One frame: HandMaskCleaner's result, in a Mat of its own.
cv::Mat CleanHandMask(const cv::Mat& probability, const cv::Mat& depth, const HandMaskOptions& options = {});

}  // namespace handpose
