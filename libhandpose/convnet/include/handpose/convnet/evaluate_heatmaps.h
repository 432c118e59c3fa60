// Heat-map accuracy of a trained network on a labelled dataset, the paper's Table I: each view's
// crop goes through the batch-1 InferenceEngine (the real-time path, fp32 or bfloat16 weights), every
// heat map through FitHeatmapPeaks, and the fitted position is compared with the true keypoint, in
// heat-map pixels (18 x 18 for the paper's network) and in image pixels (the same error scaled by the
// window's side over the heat-map side). Errors are summarised over all keypoints, per feature type
// (palm, thumb, knuckles, tips, from the NYU keypoint names) and per keypoint.
//
// The crops come from LoadCropDataset, i.e. centred on the labels' hand centre: the figure isolates
// the network (and the peak fit) from the segmentation that centres the crop at run time. A keypoint
// refiner's dataset (CropCenter::kOneKeypoint) is scored on each view's centre keypoint alone.
#pragma once

#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "handpose/convnet/convnet_model_file.h"
#include "handpose/convnet/fit_heatmap_peak.h"
#include "handpose/convnet/inference_engine.h"
#include "handpose/convnet/load_crop_dataset.h"
#include "handpose/core/progress.h"

namespace handpose {

struct HeatmapEvaluationOptions {
  // The engine's settings (weight precision of the fully connected layers, threads).
  InferenceOptions inference;
  // Peak fitting of every heat map.
  HeatmapPeakOptions peaks;
  // A view whose mean error is over this (heat-map pixels) counts as failed: most such views are
  // mirror images or a finger on the wrong one, not a few pixels off.
  double failed_view_px = 2.0;
  // Views whose PalmFacing is under -this show the back of the hand, at least this the palm.
  double facing_threshold = 0.3;

  void Check() const;
};

// Mean and standard deviation of a group of keypoint errors.
struct HeatmapErrorSummary {
  std::string name;      // "all", a feature type or a keypoint name
  std::int64_t count = 0;  // keypoint instances
  double mean_uv_error_px = 0, sd_uv_error_px = 0;        // heat-map pixels
  double mean_image_error_px = 0, sd_image_error_px = 0;  // image pixels
  double mean_confidence = 0;                             // of the fitted lobes

  nlohmann::json ToJson() const;
};

// Views grouped by how the palm faces the camera.
struct HeatmapViewGroup {
  std::string name;  // "back", "side" or "front"
  int views = 0;
  double mean_uv_error_px = 0;   // mean of the views' mean errors
  double failed_view_share = 0;  // share of the views over HeatmapEvaluationOptions::failed_view_px

  nlohmann::json ToJson() const;
};

struct HeatmapEvaluation {
  int views = 0;
  int heatmap_size = 0;
  std::string precision;  // "fp32", "bf16" or "int8" (WeightPrecisionName)
  HeatmapErrorSummary all;
  // palm, thumb, knuckles, tips (those present), then every keypoint in heat-map order.
  std::vector<HeatmapErrorSummary> feature_types;
  std::vector<HeatmapErrorSummary> keypoints;
  // Per view: mean heat-map error over its keypoints.
  std::vector<double> view_errors_px;
  // Share of the views whose mean error is over HeatmapEvaluationOptions::failed_view_px.
  double failed_view_share = 0;
  // Per view: PalmFacing of its true keypoints; NaN where the dataset lacks PALM_1-3 or its camera.
  std::vector<double> view_palm_facing;
  // back, side, front (those with views); empty where no view has a facing.
  std::vector<HeatmapViewGroup> facing_groups;
  // Per view: every keypoint's fitted peak and true position, in heat-map pixels (ToJson writes only
  // their distances, "view_keypoint_errors_px", every keypoint's, a refiner's view too).
  std::vector<std::vector<Eigen::Vector2d>> view_predicted_uv, view_truth_uv;
  // Wall time of preprocessing + network + peak fits, mean per view (not a benchmark).
  double mean_milliseconds = 0;

  // {"views", "heatmap_size", "precision", "mean_uv_error_px", "sd_uv_error_px", "mean_image_error_px",
  //  "sd_image_error_px", "mean_confidence", "failed_view_share", "feature_types": [...],
  //  "keypoints": [...], "facing_groups": [...], "view_errors_px": [...],
  //  "view_keypoint_errors_px": [[...], ...], "view_palm_facing": [...]}
  nlohmann::json ToJson() const;
};

// "palm" (PALM_*), "tips" (*_KNU3_A, thumb's included), "thumb" (the thumb's other keypoints),
// "knuckles" (the fingers' other keypoints); names that are not NYU's give "other".
std::string KeypointFeatureType(const std::string& nyu_name);

// The network's heat maps must be as many as the dataset's keypoints, its input the dataset's crops.
HeatmapEvaluation EvaluateHeatmaps(const ConvNetModel& model, const CropDataset& dataset,
                                   const HeatmapEvaluationOptions& options = {},
                                   const ProgressCallback& progress = {});
// The same for an ensemble (heatmap_ensemble.h): the members' mean heat maps are scored. The first
// member's settings are checked against the dataset; the others must match the first.
HeatmapEvaluation EvaluateHeatmaps(std::span<const ConvNetModel* const> models, const CropDataset& dataset,
                                   const HeatmapEvaluationOptions& options = {},
                                   const ProgressCallback& progress = {});

}  // namespace handpose
