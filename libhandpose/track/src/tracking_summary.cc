#include "handpose/track/tracking_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace handpose {
namespace {

// The q-quantile of values by the nearest-rank rule (values not empty).
double Quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  return values[std::min(values.size() - 1, rank == 0 ? 0 : rank - 1)];
}

}  // namespace

void TrackingSummary::AddTracked(const PoseRecord& record) {
  ++tracked_;
  for (const auto& [stage, ms] : record.timings_ms) {
    auto [it, inserted] = stage_ms_.try_emplace(stage);
    if (inserted) stage_order_.push_back(stage);
    it->second.push_back(ms);
  }
}

void TrackingSummary::AddMissing(int frame, const std::string& reason) { missing_.emplace_back(frame, reason); }

nlohmann::json TrackingSummary::ToJson(double scale, double thickness_mm) const {
  nlohmann::json json = {
      {"frames", frames()}, {"tracked", tracked_}, {"scale", scale}, {"thickness_offset_mm", thickness_mm}};
  json["missing"] = nlohmann::json::array();
  for (const auto& [frame, reason] : missing_) json["missing"].push_back({{"frame", frame}, {"reason", reason}});
  nlohmann::json timings = nlohmann::json::object();
  for (const std::string& stage : stage_order_) {
    const std::vector<double>& ms = stage_ms_.at(stage);
    const double mean = std::accumulate(ms.begin(), ms.end(), 0.0) / static_cast<double>(ms.size());
    timings[stage] = {{"mean", mean}, {"median", Quantile(ms, 0.5)}, {"p95", Quantile(ms, 0.95)}};
  }
  json["timings_ms"] = timings;
  json["stage_order"] = stage_order_;
  if (!agreements_.empty()) {
    nlohmann::json per_frame = nlohmann::json::array();
    for (const auto& [frame, agreement] : agreements_) {
      nlohmann::json item = {{"frame", frame}};
      item.update(agreement.ToJson(agreement_options_));
      per_frame.push_back(item);
    }
    json["depth_agreement"] = {{"tolerance_mm", agreement_options_.tolerance_mm},
                               {"renderer", renderer_},
                               {"frames", agreements_.size()},
                               {"mean", MeanDepthAgreement().ToJson(agreement_options_)},
                               {"per_frame", per_frame}};
  }
  return json;
}

void TrackingSummary::AddDepthAgreement(int frame, const DepthAgreement& agreement, const DepthAgreementOptions& options,
                                        const std::string& renderer) {
  agreements_.emplace_back(frame, agreement);
  agreement_options_ = options;
  renderer_ = renderer;
}

DepthAgreement TrackingSummary::MeanDepthAgreement() const {
  DepthAgreement mean;
  if (agreements_.empty()) return mean;
  double pixels = 0;
  for (const auto& [frame, agreement] : agreements_) {
    pixels += agreement.mask_pixels;
    mean.within_tolerance += agreement.within_tolerance;
    mean.mean_abs_difference_mm += agreement.mean_abs_difference_mm;
    mean.silhouette_iou += agreement.silhouette_iou;
  }
  const double n = static_cast<double>(agreements_.size());
  mean.mask_pixels = static_cast<int>(pixels / n + 0.5);
  mean.within_tolerance /= n;
  mean.mean_abs_difference_mm /= n;
  mean.silhouette_iou /= n;
  return mean;
}

std::string TrackingSummary::Describe() const {
  std::string text = std::to_string(frames()) + " frames, " + std::to_string(tracked_) + " with a pose\n";
  text += "mean ms a frame:";
  for (const std::string& stage : stage_order_) {
    const std::vector<double>& ms = stage_ms_.at(stage);
    char item[96];
    std::snprintf(item, sizeof(item), " %s %.2f", stage.c_str(),
                  std::accumulate(ms.begin(), ms.end(), 0.0) / static_cast<double>(ms.size()));
    text += item;
  }
  if (!agreements_.empty()) {
    const DepthAgreement mean = MeanDepthAgreement();
    char line[256];
    std::snprintf(line, sizeof(line),
                  "\nmodel against the depth (%zu frames, no ground truth): %.1f %% of mask pixels within %g mm, "
                  "mean |difference| %.1f mm, silhouette IoU %.3f",
                  agreements_.size(), 100 * mean.within_tolerance, agreement_options_.tolerance_mm,
                  mean.mean_abs_difference_mm, mean.silhouette_iou);
    text += line;
  }
  return text;
}

}  // namespace handpose
