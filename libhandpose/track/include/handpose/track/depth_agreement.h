// How well a fitted hand model explains the observed depth: a figure for real frames, which have no
// ground truth. Given the observed depth, the cleaned hand mask and the model's depth rendered in the
// same camera at the fitted pose, it measures
//   - the share of the mask's pixels (those with a reading) whose observed depth lies within
//     tolerance_mm of the model's (a mask pixel the model does not cover counts as outside),
//   - the mean absolute difference of the two depths over the mask pixels the model covers, and
//   - the silhouette IoU of the rendered model against the mask.
// A fit that lies on the hand scores near 1, 0 mm and 1; a pose moved by 2 cm scores far lower. The
// figures judge the fit and the mask together: a mask on a forearm is explained by no hand pose.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>

namespace handpose {

struct DepthAgreementOptions {
  // A mask pixel is explained when |observed - model| <= this (mm).
  double tolerance_mm = 10;

  void Check() const;
};

struct DepthAgreement {
  // Mask pixels with a depth reading; 0 when the mask is empty (the figures below are then 0).
  int mask_pixels = 0;
  // Share of them within the tolerance of the model's depth.
  double within_tolerance = 0;
  // Mean |observed - model| over the mask pixels with a reading that the model covers (mm).
  double mean_abs_difference_mm = 0;
  // |mask and model| / |mask or model| over all pixels.
  double silhouette_iou = 0;

  // {"mask_pixels", "within_10mm" (named for the tolerance), "mean_abs_difference_mm", "silhouette_iou"}.
  nlohmann::json ToJson(const DepthAgreementOptions& options = {}) const;
};

// depth: CV_16UC1 mm (0 = no reading); mask: CV_8UC1 (non-zero = hand); rendered: CV_32FC1 mm of the
// model (0 = no model), all of one size. Throws Error on other types or sizes.
DepthAgreement MeasureDepthAgreement(const cv::Mat& depth, const cv::Mat& mask, const cv::Mat& rendered,
                                     const DepthAgreementOptions& options = {});

// The checks of those three images' types and sizes; context names the caller in the Error.
void CheckDepthAgreementImages(const cv::Mat& depth, const cv::Mat& mask, const cv::Mat& rendered,
                               const char* context);

}  // namespace handpose
