#include "handpose/eval/evaluation_report.h"

#include <cmath>

#include "handpose/core/nyu_joints.h"

namespace handpose {

nlohmann::json JointErrorsToJson(const JointErrors& errors) {
  nlohmann::json json;
  json["frames"] = errors.frames;
  json["missing_frames"] = errors.missing_frames;
  if (errors.has_depth) {
    json["mean_error_mm"] = errors.mean_error_mm;
    json["per_joint_mm"] = errors.per_joint_mm;
    json["mean_depth_error_mm"] = errors.mean_depth_error_mm;
    json["mean_depth_bias_mm"] = errors.mean_depth_bias_mm;
  }
  json["mean_error_px"] = errors.mean_error_px;
  json["per_joint_px"] = errors.per_joint_px;
  // JSON has no NaN: a missing frame is null.
  const auto per_frame = [](const std::vector<double>& values) {
    nlohmann::json array = nlohmann::json::array();
    for (double v : values) array.push_back(std::isnan(v) ? nlohmann::json() : nlohmann::json(v));
    return array;
  };
  if (errors.has_depth) json["per_frame_mm"] = per_frame(errors.per_frame_mm);
  json["per_frame_px"] = per_frame(errors.per_frame_px);
  json["success_rate_unit"] = errors.has_depth ? "mm" : "px";
  nlohmann::json curve = nlohmann::json::array();
  for (const auto& [threshold, fraction] : errors.success_rate) curve.push_back({threshold, fraction});
  json["success_rate"] = curve;
  return json;
}

nlohmann::json EvaluationReport(const std::string& truth_name, const std::vector<NamedJointErrors>& methods) {
  nlohmann::json report;
  report["truth"] = truth_name;
  const bool nyu_joints = !methods.empty() && methods.front().errors.per_joint_px.size() ==
                                                  static_cast<std::size_t>(kNyuEvaluationJointCount);
  if (nyu_joints) report["joints"] = NyuEvaluationJointNames();
  report["predictions"] = nlohmann::json::array();
  for (const NamedJointErrors& method : methods) {
    nlohmann::json entry = JointErrorsToJson(method.errors);
    entry["name"] = method.name;
    report["predictions"].push_back(entry);
  }
  return report;
}

}  // namespace handpose
