#include "handpose/convnet/evaluate_heatmaps.h"

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "handpose/convnet/heatmap_ensemble.h"
#include "handpose/convnet/palm_facing.h"
#include "handpose/convnet/preprocess_hand.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

// Sums for a mean and a deviation.
struct Accumulator {
  std::int64_t count = 0;
  double uv = 0, uv2 = 0, image = 0, image2 = 0, confidence = 0;

  void Add(double uv_error, double image_error, double c) {
    ++count;
    uv += uv_error, uv2 += uv_error * uv_error;
    image += image_error, image2 += image_error * image_error;
    confidence += c;
  }
  HeatmapErrorSummary Summary(const std::string& name) const {
    HeatmapErrorSummary s;
    s.name = name;
    s.count = count;
    if (count == 0) return s;
    const double n = static_cast<double>(count);
    s.mean_uv_error_px = uv / n;
    s.sd_uv_error_px = std::sqrt(std::max(0.0, uv2 / n - s.mean_uv_error_px * s.mean_uv_error_px));
    s.mean_image_error_px = image / n;
    s.sd_image_error_px = std::sqrt(std::max(0.0, image2 / n - s.mean_image_error_px * s.mean_image_error_px));
    s.mean_confidence = confidence / n;
    return s;
  }
};

double ViewPalmFacing(const CropDataset& dataset, const CropSampleInfo& info) {
  if (dataset.camera.fx == 0) return std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector3d> xyz;
  for (const Eigen::Vector3d& uvd : info.keypoints_uvd) xyz.push_back(UvdToXyz(dataset.camera, uvd));
  return PalmFacing(dataset.keypoint_names, xyz).value_or(std::numeric_limits<double>::quiet_NaN());
}

// The failed views' share, and the views grouped by their palm's facing.
void SummariseViews(const HeatmapEvaluationOptions& options, HeatmapEvaluation& evaluation) {
  const std::size_t views = evaluation.view_errors_px.size();
  std::array<HeatmapViewGroup, 3> groups{{{"back"}, {"side"}, {"front"}}};
  std::array<int, 3> failed{};
  int failed_views = 0;
  for (std::size_t i = 0; i < views; ++i) {
    const double error = evaluation.view_errors_px[i], facing = evaluation.view_palm_facing[i];
    const bool is_failed = error > options.failed_view_px;
    failed_views += is_failed ? 1 : 0;
    if (!std::isfinite(facing)) continue;
    const std::size_t g = facing < -options.facing_threshold ? 0 : facing < options.facing_threshold ? 1 : 2;
    ++groups[g].views;
    groups[g].mean_uv_error_px += error;
    failed[g] += is_failed ? 1 : 0;
  }
  evaluation.failed_view_share = views == 0 ? 0 : static_cast<double>(failed_views) / static_cast<double>(views);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].views == 0) continue;
    groups[g].mean_uv_error_px /= groups[g].views;
    groups[g].failed_view_share = static_cast<double>(failed[g]) / groups[g].views;
    evaluation.facing_groups.push_back(groups[g]);
  }
}

}  // namespace

void HeatmapEvaluationOptions::Check() const {
  inference.Check();
  peaks.Check();
  CheckInput(failed_view_px > 0, "HeatmapEvaluationOptions", "failed_view_px must be positive");
  CheckInput(facing_threshold >= 0 && facing_threshold <= 1, "HeatmapEvaluationOptions",
             "facing_threshold must lie in [0, 1]");
}

nlohmann::json HeatmapViewGroup::ToJson() const {
  return {{"name", name}, {"views", views}, {"mean_uv_error_px", mean_uv_error_px}, {"failed_view_share", failed_view_share}};
}

nlohmann::json HeatmapErrorSummary::ToJson() const {
  return {{"name", name},
          {"count", count},
          {"mean_uv_error_px", mean_uv_error_px},
          {"sd_uv_error_px", sd_uv_error_px},
          {"mean_image_error_px", mean_image_error_px},
          {"sd_image_error_px", sd_image_error_px},
          {"mean_confidence", mean_confidence}};
}

nlohmann::json HeatmapEvaluation::ToJson() const {
  nlohmann::json types = nlohmann::json::array(), points = nlohmann::json::array();
  for (const HeatmapErrorSummary& s : feature_types) types.push_back(s.ToJson());
  for (const HeatmapErrorSummary& s : keypoints) points.push_back(s.ToJson());
  nlohmann::json groups = nlohmann::json::array(), facing = nlohmann::json::array();
  for (const HeatmapViewGroup& g : facing_groups) groups.push_back(g.ToJson());
  for (const double f : view_palm_facing) facing.push_back(std::isfinite(f) ? nlohmann::json(f) : nlohmann::json());
  nlohmann::json view_keypoint_errors = nlohmann::json::array();
  for (std::size_t v = 0; v < view_predicted_uv.size(); ++v) {
    nlohmann::json errors = nlohmann::json::array();
    for (std::size_t k = 0; k < view_predicted_uv[v].size(); ++k)
      errors.push_back((view_predicted_uv[v][k] - view_truth_uv[v][k]).norm());
    view_keypoint_errors.push_back(std::move(errors));
  }
  return {{"views", views},
          {"heatmap_size", heatmap_size},
          {"precision", precision},
          {"mean_uv_error_px", all.mean_uv_error_px},
          {"sd_uv_error_px", all.sd_uv_error_px},
          {"mean_image_error_px", all.mean_image_error_px},
          {"sd_image_error_px", all.sd_image_error_px},
          {"mean_confidence", all.mean_confidence},
          {"failed_view_share", failed_view_share},
          {"mean_milliseconds", mean_milliseconds},
          {"feature_types", types},
          {"keypoints", points},
          {"facing_groups", groups},
          {"view_errors_px", view_errors_px},
          {"view_keypoint_errors_px", view_keypoint_errors},
          {"view_palm_facing", facing}};
}

std::string KeypointFeatureType(const std::string& nyu_name) {
  const auto starts = [&](const char* prefix) { return nyu_name.rfind(prefix, 0) == 0; };
  const auto ends = [&](const std::string& suffix) {
    return nyu_name.size() >= suffix.size() && nyu_name.compare(nyu_name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (starts("PALM_")) return "palm";
  const bool finger = starts("F1_") || starts("F2_") || starts("F3_") || starts("F4_");
  if ((finger || starts("TH_")) && ends("KNU3_A")) return "tips";
  if (starts("TH_")) return "thumb";
  if (finger) return "knuckles";
  return "other";
}

HeatmapEvaluation EvaluateHeatmaps(const ConvNetModel& model, const CropDataset& dataset,
                                   const HeatmapEvaluationOptions& options, const ProgressCallback& progress) {
  const ConvNetModel* const members[] = {&model};
  return EvaluateHeatmaps(members, dataset, options, progress);
}

HeatmapEvaluation EvaluateHeatmaps(std::span<const ConvNetModel* const> models, const CropDataset& dataset,
                                   const HeatmapEvaluationOptions& options, const ProgressCallback& progress) {
  options.Check();
  CheckInput(!models.empty() && models.front() != nullptr, "evaluate heatmaps", "no network given");
  const ConvNetModel& model = *models.front();
  const NetworkArchitecture& arch = model.architecture;
  arch.Check();
  CheckInput(dataset.samples.size() == dataset.info.size() && !dataset.samples.empty(), "evaluate heatmaps",
             dataset.directory.string() + ": no samples");
  CheckInput(static_cast<std::size_t>(arch.heatmaps) == dataset.keypoint_names.size(), "evaluate heatmaps",
             "the network has " + std::to_string(arch.heatmaps) + " heat maps but the dataset " +
                 std::to_string(dataset.keypoint_names.size()) + " keypoints");
  CheckInput(static_cast<int>(arch.banks.size()) == model.preprocessing.levels, "evaluate heatmaps",
             "the network needs one bank per pyramid level");
  HeatmapEnsemble networks(models, options.inference);
  const int size = arch.heatmap_size;
  std::vector<Accumulator> per_keypoint(static_cast<std::size_t>(arch.heatmaps));
  std::map<std::string, Accumulator> per_type;
  Accumulator all;
  HeatmapEvaluation evaluation;
  evaluation.views = static_cast<int>(dataset.samples.size());
  evaluation.heatmap_size = size;
  evaluation.precision = WeightPrecisionName(options.inference.fc_precision);
  double seconds = 0;
  for (std::size_t i = 0; i < dataset.samples.size(); ++i) {
    const CropSample& sample = dataset.samples[i];
    const CropSampleInfo& info = dataset.info[i];
    CheckInput(sample.depth.rows == model.preprocessing.input_size && sample.keypoints.size() == per_keypoint.size(),
               "evaluate heatmaps", "sample " + std::to_string(i) + " does not match the network's input");
    const auto start = std::chrono::steady_clock::now();
    const std::vector<cv::Mat> pyramid = MakeInputPyramid(sample.depth, model.preprocessing);
    std::vector<cv::Mat> levels;
    std::vector<const float*> inputs;
    for (std::size_t b = 0; b < pyramid.size(); ++b) {
      levels.push_back(pyramid[b].isContinuous() ? pyramid[b] : pyramid[b].clone());
      CheckInput(levels.back().rows == arch.banks[b].input_size, "evaluate heatmaps",
                 "pyramid level " + std::to_string(b) + " does not match bank " + std::to_string(b));
      inputs.push_back(levels.back().ptr<float>());
    }
    const std::span<const float> maps = networks.Run(inputs);
    const std::vector<HeatmapPeak> peaks = FitHeatmapPeaks(maps, arch.heatmaps, size, options.peaks);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double to_image = info.crop.side_px / size;
    double view_sum = 0;
    int view_count = 0;
    std::vector<Eigen::Vector2d>& predicted_uv = evaluation.view_predicted_uv.emplace_back();
    std::vector<Eigen::Vector2d>& truth_uv = evaluation.view_truth_uv.emplace_back();
    for (std::size_t k = 0; k < peaks.size(); ++k) {
      const Eigen::Vector2d truth = info.crop.ImageToGrid(info.keypoints_uvd[k].head<2>(), size);
      predicted_uv.push_back(peaks[k].uv);
      truth_uv.push_back(truth);
      // A keypoint refiner's view is scored on the keypoint its crop is centred on, the one it reads.
      if (info.center_keypoint >= 0 && static_cast<int>(k) != info.center_keypoint) continue;
      ++view_count;
      const double error = (peaks[k].uv - truth).norm();
      view_sum += error;
      per_keypoint[k].Add(error, error * to_image, peaks[k].confidence);
      per_type[KeypointFeatureType(dataset.keypoint_names[k])].Add(error, error * to_image, peaks[k].confidence);
      all.Add(error, error * to_image, peaks[k].confidence);
    }
    evaluation.view_errors_px.push_back(view_sum / static_cast<double>(view_count));
    evaluation.view_palm_facing.push_back(ViewPalmFacing(dataset, info));
    if (progress) progress(static_cast<std::int64_t>(i) + 1, static_cast<std::int64_t>(dataset.samples.size()));
  }
  evaluation.all = all.Summary("all");
  for (const char* type : {"palm", "thumb", "knuckles", "tips", "other"}) {
    const auto found = per_type.find(type);
    if (found != per_type.end()) evaluation.feature_types.push_back(found->second.Summary(type));
  }
  for (std::size_t k = 0; k < per_keypoint.size(); ++k) {
    evaluation.keypoints.push_back(per_keypoint[k].Summary(dataset.keypoint_names[k]));
  }
  evaluation.mean_milliseconds = 1000 * seconds / static_cast<double>(dataset.samples.size());
  SummariseViews(options, evaluation);
  return evaluation;
}

}  // namespace handpose
