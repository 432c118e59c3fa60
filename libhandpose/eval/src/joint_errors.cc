#include "handpose/eval/joint_errors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "handpose/core/error.h"

namespace handpose {

void JointErrorOptions::Check() const {
  CheckInput(max_threshold_mm > 0 && max_threshold_px > 0, "JointErrorOptions", "thresholds must be positive");
  CheckInput(threshold_step > 0, "JointErrorOptions", "threshold_step must be positive");
}

double JointErrors::SuccessAt(double threshold) const {
  double fraction = 0;
  for (const auto& [t, f] : success_rate) {
    if (t <= threshold + 1e-9) fraction = f;
  }
  return fraction;
}

JointErrors EvaluateJoints(const JointFrames& truth_uvd, const JointFrames& predicted_uvd, bool predictions_have_depth,
                           const CameraIntrinsics& camera, const JointErrorOptions& options) {
  options.Check();
  camera.Check();
  CheckInput(!truth_uvd.empty(), "evaluation", "the ground truth has no frames");
  CheckInput(predicted_uvd.size() >= truth_uvd.size(), "evaluation",
             "predictions cover " + std::to_string(predicted_uvd.size()) + " frames, the ground truth " +
                 std::to_string(truth_uvd.size()));
  const Eigen::Index joints = truth_uvd[0].rows();
  JointErrors result;
  result.frames = static_cast<int>(truth_uvd.size());
  result.has_depth = predictions_have_depth;
  result.per_joint_mm.assign(static_cast<std::size_t>(joints), 0.0);
  result.per_joint_px.assign(static_cast<std::size_t>(joints), 0.0);
  std::vector<double> worst_per_frame(truth_uvd.size(), 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  result.per_frame_px.assign(truth_uvd.size(), nan);
  if (predictions_have_depth) result.per_frame_mm.assign(truth_uvd.size(), nan);

  for (std::size_t f = 0; f < truth_uvd.size(); ++f) {
    const JointFrame& truth = truth_uvd[f];
    const JointFrame& predicted = predicted_uvd[f];
    if (truth.rows() != joints || predicted.rows() != joints) {
      throw Error("evaluation: frame " + std::to_string(f + 1) + " has " + std::to_string(predicted.rows()) +
                  " predicted and " + std::to_string(truth.rows()) + " true joints, expected " + std::to_string(joints));
    }
    // A frame without a prediction (all NaN: the tracker found no hand) fails at every threshold and
    // is left out of the means.
    if (predicted.array().isNaN().all()) {
      ++result.missing_frames;
      worst_per_frame[f] = std::numeric_limits<double>::infinity();
      continue;
    }
    CheckInput(predicted.allFinite(), "evaluation",
               "predicted frame " + std::to_string(f + 1) + " holds a non-finite value");
    double frame_px = 0, frame_mm = 0;
    for (Eigen::Index j = 0; j < joints; ++j) {
      const double error_px = (truth.row(j).head<2>() - predicted.row(j).head<2>()).norm();
      result.per_joint_px[static_cast<std::size_t>(j)] += error_px;
      frame_px += error_px;
      double frame_error = error_px;
      if (predictions_have_depth) {
        if (!(truth(j, 2) > 0)) {
          throw Error("evaluation: ground-truth frame " + std::to_string(f + 1) + ", joint " + std::to_string(j + 1) +
                      " has no depth");
        }
        const Eigen::Vector3d truth_xyz = UvdToXyz(camera, truth.row(j).transpose());
        const Eigen::Vector3d predicted_xyz = UvdToXyz(camera, predicted.row(j).transpose());
        frame_error = (truth_xyz - predicted_xyz).norm();
        result.per_joint_mm[static_cast<std::size_t>(j)] += frame_error;
        frame_mm += frame_error;
        result.mean_depth_error_mm += std::abs(predicted(j, 2) - truth(j, 2));
        result.mean_depth_bias_mm += predicted(j, 2) - truth(j, 2);
      }
      worst_per_frame[f] = std::max(worst_per_frame[f], frame_error);
    }
    result.per_frame_px[f] = frame_px / static_cast<double>(joints);
    if (predictions_have_depth) result.per_frame_mm[f] = frame_mm / static_cast<double>(joints);
  }

  const auto frames = static_cast<double>(truth_uvd.size());
  const double predicted_frames = std::max(1.0, frames - result.missing_frames);
  for (std::size_t j = 0; j < result.per_joint_px.size(); ++j) {
    result.per_joint_px[j] /= predicted_frames;
    result.per_joint_mm[j] /= predicted_frames;
  }
  const auto mean = [](const std::vector<double>& values) {
    double sum = 0;
    for (double v : values) sum += v;
    return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
  };
  result.mean_error_px = mean(result.per_joint_px);
  if (predictions_have_depth) {
    result.mean_error_mm = mean(result.per_joint_mm);
    const double joint_frames = predicted_frames * static_cast<double>(std::max<Eigen::Index>(joints, 1));
    result.mean_depth_error_mm /= joint_frames;
    result.mean_depth_bias_mm /= joint_frames;
  } else {
    result.per_joint_mm.clear();
  }

  std::sort(worst_per_frame.begin(), worst_per_frame.end());
  const double max_threshold = predictions_have_depth ? options.max_threshold_mm : options.max_threshold_px;
  const auto steps = static_cast<int>(std::floor(max_threshold / options.threshold_step + 1e-9));
  for (int i = 0; i <= steps; ++i) {
    const double threshold = i * options.threshold_step;
    const auto within = std::upper_bound(worst_per_frame.begin(), worst_per_frame.end(), threshold) - worst_per_frame.begin();
    result.success_rate.emplace_back(threshold, static_cast<double>(within) / frames);
  }
  return result;
}

}  // namespace handpose
