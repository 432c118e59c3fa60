// Loads the frames of a segmentation dataset (synth's layout: depth_<k>_<f>.png with
// mask_<k>_<f>.png, every camera) for training and evaluating the forest, and measures segmentation
// errors the way the paper does.
#pragma once

#include <filesystem>
#include <vector>

#include "handpose/forest/train_forest.h"

namespace handpose {

struct SegmentationFrameFiles {
  std::filesystem::path depth, mask;
};

// The (depth, mask) pairs in the folder, in camera then frame order, without reading them. Throws
// Error naming the folder if it is missing or holds no masks.
std::vector<SegmentationFrameFiles> ListSegmentationDataset(const std::filesystem::path& directory);

// One pair, depth converted to mm with depth_unit_mm. Throws Error naming a file that is missing or
// damaged, or a mask that does not fit its depth frame.
ForestTrainingImage LoadSegmentationFrame(const SegmentationFrameFiles& files, double depth_unit_mm = 1.0);

// Every pair of the folder, loaded (ListSegmentationDataset, then LoadSegmentationFrame).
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
