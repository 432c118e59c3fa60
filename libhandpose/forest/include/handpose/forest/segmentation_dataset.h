// Loads the frames of a segmentation dataset (synth's layout: depth_<k>_<f>.png with
// mask_<k>_<f>.png, every camera) for training and evaluating the forest, and measures segmentation
// errors the way the paper does.
#pragma once

#include <filesystem>
#include <vector>

#include "handpose/forest/train_forest.h"

namespace handpose {

// Every (depth, mask) pair in the folder, in camera then frame order; depth converted to mm with
// depth_unit_mm. Throws Error naming the folder if it holds no pairs, or a file that is damaged.
std::vector<ForestTrainingImage> LoadSegmentationDataset(const std::filesystem::path& directory, double depth_unit_mm = 1.0);

struct SegmentationErrors {
  double hand_pixels = 0;       // true hand pixels with depth
  double false_positives = 0;   // background labelled hand
  double false_negatives = 0;   // hand labelled background
  // The paper's measure: wrong pixels over hand pixels; and how the errors split.
  double ErrorRatio() const { return hand_pixels > 0 ? (false_positives + false_negatives) / hand_pixels : 0; }
  double FalsePositiveShare() const;
  double FalseNegativeShare() const;
  void Add(const SegmentationErrors& other);
};

// Errors of a predicted mask (non-zero = hand) against the truth, over pixels with depth.
SegmentationErrors CompareMasks(const cv::Mat& predicted, const cv::Mat& truth, const cv::Mat& depth);

}  // namespace handpose
