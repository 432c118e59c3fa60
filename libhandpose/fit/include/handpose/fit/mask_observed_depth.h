// What the fitting objective compares the rendered hand with: the observed depth near the hand only,
// and the region of interest the tiles show.
#pragma once

#include <opencv2/core/mat.hpp>

#include "handpose/core/camera.h"

namespace handpose {

struct ObservedHand {
  cv::Mat depth;      // CV_32FC1 mm: depth near the hand, -(depth - margin) at every other reading, 0: none
  cv::Rect region;    // the hand mask's bounding box grown by region_margin, clipped; empty: no hand
  int hand_pixels = 0;  // mask pixels with depth
  double median_depth_mm = 0;
};

// depth: CV_16UC1 mm; hand_mask: CV_8UC1 of its size. Kept as depth: pixels within an image-space
// dilation of the mask by margin_mm at the hand's median depth whose depth lies within margin_mm of
// the hand's depth range. Every other reading (arm, body, room, occluders) is kept as
// -(depth - margin_mm): the data term then charges a model drawn in front of it, not one behind it.
ObservedHand MaskObservedDepth(const cv::Mat& depth, const cv::Mat& hand_mask, const CameraIntrinsics& camera,
                               double margin_mm, double region_margin);

}  // namespace handpose
