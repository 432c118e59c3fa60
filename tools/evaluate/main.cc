// evaluate: accuracy of keypoint predictions against ground truth (NYU metrics), as a table on
// stdout, an optional JSON report and an optional success-rate plot.
//   evaluate joints --truth LABELS --pred PRED [--pred PRED2 ...] (PRED: also poses.jsonl) [--camera nyu|FILE]
//                   [--plot out.png] [--report out.json]
//   evaluate segmentation --data DIR [--forest forest.bin] [--report out.json] [--raw]
//   evaluate fit --truth DIR --pred DIR [--camera-view K] [--report out.json]
//   evaluate heatmaps --data DIR [--convnet convnet.bin ...] [--precision fp32|bf16|int8]
//                     [--report out.json]
//                     [--worst-views DIR [--worst-count N]]
// Without --forest or --convnet the shipped models are used (core/find_model_file.h).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numeric>
#include <optional>

#include <opencv2/core.hpp>

#include "common/forest_options.h"
#include "common/option_checks.h"
#include "common/output_checks.h"
#include "common/run_tool.h"
#include "handpose/convnet/draw_heatmap_view.h"
#include "handpose/convnet/evaluate_heatmaps.h"
#include "handpose/convnet/weight_precision.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/find_model_file.h"
#include "handpose/eval/evaluation_report.h"
#include "handpose/forest/clean_hand_mask.h"
#include "handpose/forest/segmentation_dataset.h"
#include "handpose/eval/load_joint_file.h"
#include "handpose/eval/success_plot.h"
#include "handpose/fit/evaluate_fit.h"
#include "handpose/ik/pose_record.h"

namespace {

// Pictures of the `count` views with the largest mean heat-map error, worst first:
// <rank>_camera<c>_frame<f>_<error>px.png.
void WriteWorstViews(const std::filesystem::path& folder, int count, const handpose::CropDataset& dataset,
                     const handpose::HeatmapEvaluation& evaluation) {
  std::filesystem::create_directories(folder);
  std::vector<std::size_t> order(evaluation.view_errors_px.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return evaluation.view_errors_px[a] > evaluation.view_errors_px[b];
  });
  order.resize(std::min(order.size(), static_cast<std::size_t>(count)));
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    const std::size_t i = order[rank];
    char name[96];
    std::snprintf(name, sizeof(name), "%03zu_camera%d_frame%07d_%.2fpx.png", rank + 1, dataset.info[i].camera,
                  dataset.info[i].frame, evaluation.view_errors_px[i]);
    handpose::WriteColorPng(folder / name, handpose::DrawHeatmapView(dataset.samples[i].depth, evaluation.view_truth_uv[i],
                                                                evaluation.view_predicted_uv[i], evaluation.heatmap_size));
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Evaluates keypoint predictions against ground truth with the NYU hand pose metrics.", "evaluate"};
  app.require_subcommand(1);
  CLI::App* joints = app.add_subcommand("joints", "Mean 3D/2D joint errors, per-joint errors, success-rate curves");
  std::string truth_path;
  std::vector<std::string> prediction_paths;
  std::string camera_name = "nyu";
  std::string plot_path;
  std::string report_path;
  int view = 1;
  handpose::JointErrorOptions options;
  joints->add_option("--truth", truth_path, "Ground truth: 14-joint uvd text file or joint_data.mat")
      ->required()->check(CLI::ExistingFile);
  joints->add_option("--pred", prediction_paths,
                     "Predictions: 14-joint uvd text file, test_predictions.mat, joint_data.mat or poses.jsonl (repeatable)")
      ->required()->check(CLI::ExistingFile);
  int pred_hand = 0;
  joints->add_option("--pred-hand", pred_hand, "poses.jsonl of several hands (track --hands 2): score the hand of this id")
      ->check(handpose::Count(1, 1000000));
  std::string pred_side;
  joints->add_option("--pred-side", pred_side, "poses.jsonl of several hands: score the hand of this side")
      ->check(CLI::IsMember({"right", "left"}));
  joints->add_option("--camera", camera_name, "Camera preset (nyu, sr305) or camera file for uvd -> xyz")
      ->capture_default_str();
  joints->add_option("--view", view, "Camera of a joint_data.mat to evaluate (1-based)")
      ->check(handpose::Count(1, handpose::kMaxCamera))
      ->capture_default_str();
  joints->add_option("--max-threshold-mm", options.max_threshold_mm, "Largest success-rate threshold (mm)")
      ->check(handpose::FiniteRange(0, 10000, handpose::RangeEnd::kOpen, handpose::RangeEnd::kClosed))
      ->capture_default_str();
  joints->add_option("--plot", plot_path, "Write the success-rate plot to this PNG");
  joints->add_option("--report", report_path, "Write the JSON report to this file");

  CLI::App* segmentation = app.add_subcommand("segmentation", "Forest segmentation errors against ground-truth masks");
  std::string forest_path, data_path, segmentation_report;
  bool raw = false;
  segmentation->add_option("--forest", forest_path, "Forest file (default: the shipped forest.bin)")
      ->check(CLI::ExistingFile);
  segmentation->add_option("--data", data_path, "Dataset with depth and mask PNGs (synth's layout)")->required()
      ->check(CLI::ExistingDirectory);
  segmentation->add_option("--report", segmentation_report, "Write the JSON report to this file");
  segmentation->add_flag("--raw", raw, "Score the thresholded forest output without the mask clean-up");
  handpose::ForestInferenceOptions inference;
  handpose::HandMaskOptions mask_options;
  handpose::AddForestInferenceOptions(*segmentation, inference);
  handpose::AddHandMaskOptions(*segmentation, mask_options);

  CLI::App* fit = app.add_subcommand("fit", "Fitted labels (fit-dataset) against a synthetic dataset's truth");
  std::string fit_truth, fit_prediction, fit_report;
  int fit_view = 1;
  fit->add_option("--truth", fit_truth, "Dataset with the true joint_data.mat and coefficients.txt")->required()
      ->check(CLI::ExistingDirectory);
  fit->add_option("--pred", fit_prediction, "fit-dataset's output folder")->required()->check(CLI::ExistingDirectory);
  fit->add_option("--view", fit_view, "Camera of joint_data.mat compared (1-based)")
      ->check(handpose::Count(1, handpose::kMaxCamera))
      ->capture_default_str();
  fit->add_option("--report", fit_report, "Write the JSON report to this file");

  CLI::App* heatmaps = app.add_subcommand("heatmaps", "ConvNet heat-map UV error (peak fits) on a labelled dataset");
  std::vector<std::string> convnet_paths;
  std::string heatmap_data, heatmap_report, precision = "fp32", heatmap_camera = "nyu";
  std::vector<int> heatmap_cameras;
  heatmaps->add_option("--convnet", convnet_paths,
                       "ConvNet model file (train-convnet; default: the shipped convnet.bin); repeated: an "
                       "ensemble, the members' heat maps averaged");
  heatmaps->add_option("--data", heatmap_data, "Dataset folder in NYU's layout with joint_data.mat")->required();
  heatmaps->add_option("--precision", precision, "Fully connected weights: fp32, bf16 or int8")
      ->check(CLI::IsMember({"fp32", "bf16", "int8"}))->capture_default_str();
  heatmaps->add_option("--camera", heatmap_camera, "Camera preset (nyu, sr305) or camera file of the dataset")
      ->capture_default_str();
  heatmaps->add_option("--cameras", heatmap_cameras, "Camera views to evaluate, 1-based (default: all)")
      ->check(handpose::Count(1, handpose::kMaxCamera));
  heatmaps->add_option("--report", heatmap_report, "Write the JSON report to this file");
  std::string worst_views;
  int worst_count = 20;
  heatmaps->add_option("--worst-views", worst_views,
                       "Write a picture of each of the worst views here (crop, true keypoints green, peaks red)");
  heatmaps->add_option("--worst-count", worst_count, "How many of the worst views --worst-views draws")
      ->check(handpose::Count(1, 1000000))->capture_default_str();

  return handpose::RunTool(app, argc, argv, [&] {
    if (*heatmaps) {
      std::vector<handpose::FlagPath> inputs = {{"--data", heatmap_data}, {"--camera", heatmap_camera}};
      for (const std::string& path : convnet_paths) inputs.push_back({"--convnet", path});
      handpose::CheckOutputs({{"--report", heatmap_report}}, inputs);
      // --worst-views may be the dataset's folder (<rank>_camera<k>_frame<f>_<error>px.png, no dataset name).
      std::vector<handpose::FlagPath> files(inputs.begin() + 1, inputs.end());
      if (!std::filesystem::is_directory(heatmap_data)) files.push_back(inputs.front());
      handpose::CheckOutputsAreNotInputs({{"--worst-views", worst_views}}, files);
      if (convnet_paths.empty()) {
        convnet_paths.push_back(handpose::FindModelFile(handpose::kDefaultConvNetFile, "ConvNet").string());
      }
      std::vector<handpose::ConvNetModel> models;
      for (const std::string& path : convnet_paths) models.push_back(handpose::ReadConvNetFile(path));
      std::vector<const handpose::ConvNetModel*> members;
      for (const handpose::ConvNetModel& model : models) members.push_back(&model);
      handpose::CropDatasetOptions dataset_options;
      dataset_options.camera = handpose::LoadCamera(heatmap_camera).intrinsics;
      dataset_options.cameras = heatmap_cameras;
      const handpose::CropDataset dataset = handpose::LoadCropDataset(heatmap_data, models.front().preprocessing, dataset_options);
      handpose::HeatmapEvaluationOptions options;
      options.inference.fc_precision = handpose::ParseWeightPrecision(precision);
      const handpose::HeatmapEvaluation evaluation = handpose::EvaluateHeatmaps(members, dataset, options);
      std::printf("%d views, %s weights, heat maps %dx%d\n", evaluation.views, evaluation.precision.c_str(),
                  evaluation.heatmap_size, evaluation.heatmap_size);
      std::printf("%-12s %7s %14s %9s %14s %9s %6s\n", "feature", "count", "heat-map px", "sd", "image px", "sd", "conf");
      std::vector<handpose::HeatmapErrorSummary> rows = evaluation.feature_types;
      rows.push_back(evaluation.all);
      for (const handpose::HeatmapErrorSummary& s : rows) {
        std::printf("%-12s %7lld %14.3f %9.3f %14.2f %9.2f %6.3f\n", s.name.c_str(), static_cast<long long>(s.count),
                    s.mean_uv_error_px, s.sd_uv_error_px, s.mean_image_error_px, s.sd_image_error_px, s.mean_confidence);
      }
      std::printf("views over %.1f px: %.1f %%; by the palm's facing (PALM_1-3):", options.failed_view_px,
                  100 * evaluation.failed_view_share);
      for (const handpose::HeatmapViewGroup& g : evaluation.facing_groups) {
        std::printf(" %s %d views %.3f px (%.1f %% over)", g.name.c_str(), g.views, g.mean_uv_error_px,
                    100 * g.failed_view_share);
      }
      std::printf("\n");
      if (!heatmap_report.empty()) {
        nlohmann::json report = evaluation.ToJson();
        report["convnet"] = convnet_paths.size() == 1 ? nlohmann::json(convnet_paths.front()) : nlohmann::json(convnet_paths);
        report["data"] = heatmap_data;
        handpose::WriteFileAtomically(heatmap_report, report.dump(2) + "\n");
      }
      if (!worst_views.empty()) WriteWorstViews(worst_views, worst_count, dataset, evaluation);
      return;
    }
    if (*fit) {
      handpose::CheckOutputs({{"--report", fit_report}}, {{"--truth", fit_truth}, {"--pred", fit_prediction}});
      const handpose::FitEvaluation evaluation = handpose::EvaluateFit(fit_truth, fit_prediction, fit_view);
      std::printf("%d frames: mean keypoint error %.3f mm (36 keypoints), %.3f mm (14 evaluation keypoints), "
                  "%.1f %% of frames over 10 mm, worst frame %.2f mm; coefficients: position %.2f mm, angles %.4f rad\n",
                  evaluation.frames, evaluation.mean_error_mm, evaluation.mean_evaluation_error_mm,
                  100 * evaluation.share_over_10mm, evaluation.max_frame_error_mm, evaluation.mean_position_error_mm,
                  evaluation.mean_angle_error);
      std::printf("by part:");
      for (const auto& [part, error] : evaluation.part_errors_mm) std::printf(" %s %.2f mm", part.c_str(), error);
      std::printf("\n");
      if (!fit_report.empty()) handpose::WriteFileAtomically(fit_report, evaluation.ToJson().dump(2) + "\n");
      return;
    }
    if (*segmentation) {
      handpose::CheckOutputs({{"--report", segmentation_report}}, {{"--forest", forest_path}, {"--data", data_path}});
      const handpose::DecisionForest forest =
          handpose::ReadForestFile(handpose::FindModelFile(handpose::kDefaultForestFile, "forest", forest_path));
      const std::vector<handpose::ForestTrainingImage> images = handpose::LoadSegmentationDataset(data_path);
      handpose::SegmentationErrors total;
      nlohmann::json per_frame = nlohmann::json::array();
      for (const handpose::ForestTrainingImage& image : images) {
        const cv::Mat probability = forest.HandProbability(image.depth, inference);
        const cv::Mat predicted = raw ? cv::Mat((probability > mask_options.threshold) & (image.depth > 0))
                                      : handpose::CleanHandMask(probability, image.depth, mask_options);
        const handpose::SegmentationErrors errors = handpose::CompareMasks(predicted, image.mask, image.depth);
        total.Add(errors);
        per_frame.push_back({{"error_ratio", errors.ErrorRatio()}, {"false_positive_share", errors.FalsePositiveShare()},
                             {"false_negative_share", errors.FalseNegativeShare()}, {"hand_pixels", errors.hand_pixels}});
      }
      std::printf("%zu frames: error ratio %.4f (false positives %.1f %%, false negatives %.1f %%)\n", images.size(),
                  total.ErrorRatio(), 100 * total.FalsePositiveShare(), 100 * total.FalseNegativeShare());
      if (!segmentation_report.empty()) {
        const nlohmann::json report = {{"frames", images.size()}, {"error_ratio", total.ErrorRatio()},
                                       {"false_positive_share", total.FalsePositiveShare()},
                                       {"false_negative_share", total.FalseNegativeShare()}, {"per_frame", per_frame}};
        handpose::WriteFileAtomically(segmentation_report, report.dump(2) + "\n");
      }
      return;
    }
    std::vector<handpose::FlagPath> inputs = {{"--truth", truth_path}, {"--camera", camera_name}};
    for (const std::string& path : prediction_paths) inputs.push_back({"--pred", path});
    handpose::CheckOutputs({{"--report", report_path}, {"--plot", plot_path}}, inputs);
    const handpose::Camera camera = handpose::LoadCamera(camera_name);
    const handpose::JointFile truth = handpose::LoadJointFile(truth_path, view);
    if (!truth.has_depth) throw handpose::Error(truth_path + ": ground truth must have depth (u, v, d)");
    std::vector<handpose::NamedJointErrors> methods;
    for (const std::string& path : prediction_paths) {
      handpose::JointFile prediction;
      if (std::filesystem::path(path).extension() == ".jsonl") {  // poses.jsonl of fit-keypoints or track
        prediction.name = std::filesystem::path(path).stem().string();
        std::vector<handpose::PoseRecord> records = handpose::ReadPoseRecords(path);
        if (pred_hand > 0 || !pred_side.empty()) {
          records = handpose::SelectPoseRecords(
              records, pred_hand > 0 ? std::optional<int>(pred_hand) : std::nullopt,
              pred_side.empty() ? std::nullopt : std::optional(handpose::ParseHandSide(pred_side, "--pred-side")));
        }
        try {
          prediction.uvd = handpose::PoseRecordsUvd(records, static_cast<int>(truth.uvd.size()));
        } catch (const handpose::Error& e) {
          throw handpose::Error(path + ": " + e.what() + " (--pred-hand or --pred-side)");
        }
        prediction.has_depth = true;
      } else {
        prediction = handpose::LoadJointFile(path, view);
      }
      methods.push_back({prediction.name, handpose::EvaluateJoints(truth.uvd, prediction.uvd, prediction.has_depth,
                                                                   camera.intrinsics, options)});
    }
    std::printf("%-36s %7s %10s %10s %8s %8s %8s\n", "method", "frames", "mean mm", "mean px", "<=20mm", "<=40mm",
                "<=80mm");
    for (const auto& method : methods) {
      const handpose::JointErrors& e = method.errors;
      if (e.has_depth) {
        std::printf("%-36s %7d %10.3f %10.3f %8.3f %8.3f %8.3f\n", method.name.c_str(), e.frames, e.mean_error_mm,
                    e.mean_error_px, e.SuccessAt(20), e.SuccessAt(40), e.SuccessAt(80));
      } else {
        std::printf("%-36s %7d %10s %10.3f %8s %8s %8s\n", method.name.c_str(), e.frames, "-", e.mean_error_px, "-",
                    "-", "-");
      }
    }
    for (const auto& method : methods) {
      if (method.errors.has_depth) {
        std::printf("%s: depth part of the error: mean |d error| %.3f mm, bias %+.3f mm (positive: too far)\n",
                    method.name.c_str(), method.errors.mean_depth_error_mm, method.errors.mean_depth_bias_mm);
      }
    }
    for (const auto& method : methods) {
      if (method.errors.missing_frames > 0) {
        std::printf("%s: %d of %d frames without a prediction (failures in the success rate, not in the means)\n",
                    method.name.c_str(), method.errors.missing_frames, method.errors.frames);
      }
    }
    // The plot first: drawing it can fail, and a failed run must not have rewritten its report.
    if (!plot_path.empty()) handpose::WriteSuccessPlot(plot_path, methods);
    if (!report_path.empty()) {
      handpose::WriteFileAtomically(report_path, handpose::EvaluationReport(truth_path, methods).dump(2) + "\n");
    }
  });
}
