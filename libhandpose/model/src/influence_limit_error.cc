#include "handpose/model/influence_limit_error.h"

#include <algorithm>

#include "handpose/core/random.h"

namespace handpose {

InfluenceLimitError MeasureInfluenceLimitError(const HandModel& model, int max_influences, int poses, std::uint64_t seed) {
  InfluenceLimitError result;
  result.max_influences = max_influences;
  const HandModel limited(LimitInfluences(model.mesh(), max_influences), model.keypoints(), model.source());
  std::vector<int> changed;
  for (int v = 0; v < model.mesh().vertex_count(); ++v) {
    if (model.mesh().influences[static_cast<std::size_t>(v)].size() > static_cast<std::size_t>(max_influences)) changed.push_back(v);
  }
  result.vertices_changed = static_cast<int>(changed.size());
  if (changed.empty()) return result;
  Rng rng(seed);
  Eigen::Matrix3Xf full, reduced;
  double sum = 0;
  for (int p = 0; p < poses; ++p) {
    PoseCoefficients pose = PoseCoefficients::Zero();
    pose[coeff::kPositionZ] = 500;
    for (int i = coeff::kWristTheta; i < kPoseCoefficientCount; ++i) {
      const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(i)];
      pose[i] = rng.Uniform(info.lower, info.upper);
    }
    model.PoseMesh(pose, 1.0, full);
    limited.PoseMesh(pose, 1.0, reduced);
    for (int v : changed) {
      const double error = (full.col(v) - reduced.col(v)).norm();
      sum += error;
      result.max_error_mm = std::max(result.max_error_mm, error);
    }
  }
  result.mean_error_mm = sum / (static_cast<double>(poses) * static_cast<double>(changed.size()));
  return result;
}

}  // namespace handpose
