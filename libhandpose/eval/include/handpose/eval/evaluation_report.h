// The JSON report of `evaluate joints` (docs/formats.md, "Evaluation report"): per prediction file,
// frames, mean_error_mm (3D predictions only), mean_error_px, per_joint_mm, per_joint_px,
// success_rate as [[threshold, fraction], ...] and its unit.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "handpose/eval/success_plot.h"

namespace handpose {

nlohmann::json JointErrorsToJson(const JointErrors& errors);

// {"truth": truth_name, "joints": [...14 names...], "predictions": [{"name": ..., ...}, ...]}
nlohmann::json EvaluationReport(const std::string& truth_name, const std::vector<NamedJointErrors>& methods);

}  // namespace handpose
