// A picture of one view of `evaluate heatmaps`, for looking at the network's failures one by one:
// the normalised depth crop the network saw (near dark, far and background white), enlarged, with
// each keypoint's true position (green) and fitted heat-map peak (red) joined by a yellow line, and
// the keypoint's index beside the truth. For looking at, not for measuring.
#pragma once

#include <span>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "handpose/convnet/hand_crop.h"

namespace handpose {

struct HeatmapViewOptions {
  // Each crop pixel becomes enlargement x enlargement picture pixels.
  int enlargement = 4;
  // Write each keypoint's index beside its true position.
  bool label_keypoints = true;

  void Check() const;
};

// crop_depth: CV_32FC1 in [0, 1], the network's finest input. truth_uv and predicted_uv: the same
// keypoints in heat-map pixels of a heatmap_size grid over the crop. Returns 8-bit BGR.
cv::Mat DrawHeatmapView(const cv::Mat& crop_depth, std::span<const Eigen::Vector2d> truth_uv,
                        std::span<const Eigen::Vector2d> predicted_uv, int heatmap_size,
                        const HeatmapViewOptions& options = {});

}  // namespace handpose
