// Training-time augmentation (paper section 5.1: random rotation, scale and translation of the
// inputs, made in a background thread): a random similarity transform about the crop's centre,
// applied to the normalised depth crop (new pixels read as background, 1) and to its keypoints alike.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "handpose/core/random.h"

namespace handpose {

// One training example before the pyramid: the normalised depth crop (CV_32FC1, input_size^2, in
// [0, 1], CropNormalizedDepth) and the keypoints in crop pixels (HandCrop::ImageToCrop).
struct CropSample {
  cv::Mat depth;
  std::vector<Eigen::Vector2d> keypoints;
  // The one heat map this sample trains (the keypoint refiner's samples: their centre keypoint's),
  // or -1 for every map.
  int only_heatmap = -1;
};

struct AugmentationOptions {
  // Rotation uniform in [-max_rotation_deg, max_rotation_deg] degrees.
  double max_rotation_deg = 15;
  // Scale uniform in [min_scale, max_scale].
  double min_scale = 0.9;
  double max_scale = 1.1;
  // Shift uniform in [-max_shift_px, max_shift_px] crop pixels, each axis.
  double max_shift_px = 4;

  void Check() const;
  nlohmann::json ToJson() const;
};

// The sample moved by a transform drawn from rng (4 numbers: rotation, scale, shift x, shift y).
CropSample AugmentCrop(const CropSample& sample, const AugmentationOptions& options, Rng& rng);

}  // namespace handpose
