#include "handpose/fit/evaluate_fit.h"

#include <algorithm>
#include <cmath>

#include "handpose/core/dataset_layout.h"
#include "handpose/core/error.h"
#include "handpose/core/nyu_joints.h"
#include "handpose/core/nyu_mat_files.h"
#include "handpose/model/pose_file.h"

namespace handpose {

nlohmann::json FitEvaluation::ToJson() const {
  return {{"frames", frames},
          {"mean_error_mm", mean_error_mm},
          {"mean_evaluation_error_mm", mean_evaluation_error_mm},
          {"share_over_10mm", share_over_10mm},
          {"max_frame_error_mm", max_frame_error_mm},
          {"mean_position_error_mm", mean_position_error_mm},
          {"mean_angle_error", mean_angle_error},
          {"frame_errors_mm", frame_errors_mm}};
}

FitEvaluation EvaluateFit(const std::filesystem::path& truth, const std::filesystem::path& prediction, int camera) {
  const NyuJointData truth_joints = ReadNyuJointData(truth / kJointDataFileName);
  const NyuJointData predicted_joints = ReadNyuJointData(prediction / kJointDataFileName);
  const auto view = static_cast<std::size_t>(camera - 1);
  if (camera < 1 || view >= truth_joints.joint_xyz.size()) {
    ThrowFileError(truth / kJointDataFileName, "has no camera " + std::to_string(camera));
  }
  if (view >= predicted_joints.joint_xyz.size()) {
    ThrowFileError(prediction / kJointDataFileName, "has no camera " + std::to_string(camera));
  }
  const JointFrames& a = truth_joints.joint_xyz[view];
  const JointFrames& b = predicted_joints.joint_xyz[view];
  if (b.size() > a.size()) {
    ThrowFileError(prediction / kJointDataFileName, "has " + std::to_string(b.size()) + " frames, the truth " + std::to_string(a.size()));
  }
  CheckInput(!b.empty(), (prediction / kJointDataFileName).string(), "holds no frames");
  FitEvaluation evaluation;
  evaluation.frames = static_cast<int>(b.size());
  const auto& evaluation_joints = NyuEvaluationJointIndices();
  double sum = 0, evaluation_sum = 0;
  int over = 0;
  for (std::size_t f = 0; f < b.size(); ++f) {
    double frame_sum = 0;
    for (int j = 0; j < kNyuJointCount; ++j) frame_sum += (a[f].row(j) - b[f].row(j)).norm();
    for (int j : evaluation_joints) evaluation_sum += (a[f].row(j) - b[f].row(j)).norm();
    const double frame_mean = frame_sum / kNyuJointCount;
    evaluation.frame_errors_mm.push_back(frame_mean);
    evaluation.max_frame_error_mm = std::max(evaluation.max_frame_error_mm, frame_mean);
    over += frame_mean > 10.0 ? 1 : 0;
    sum += frame_mean;
  }
  evaluation.mean_error_mm = sum / static_cast<double>(b.size());
  evaluation.mean_evaluation_error_mm = evaluation_sum / static_cast<double>(b.size() * evaluation_joints.size());
  evaluation.share_over_10mm = static_cast<double>(over) / static_cast<double>(b.size());

  const std::vector<PoseCoefficients> truth_poses = ReadPoseFile(truth / "coefficients.txt");
  const std::vector<PoseCoefficients> predicted_poses = ReadPoseFile(prediction / "coefficients.txt");
  if (predicted_poses.size() != b.size() || truth_poses.size() < b.size()) {
    ThrowFileError(prediction / "coefficients.txt", "holds " + std::to_string(predicted_poses.size()) + " poses for " +
                                                        std::to_string(b.size()) + " frames of keypoints");
  }
  double position = 0, angle = 0;
  for (std::size_t f = 0; f < predicted_poses.size(); ++f) {
    const PoseCoefficients difference = (truth_poses[f] - predicted_poses[f]).cwiseAbs();
    position += difference.head<3>().mean();
    angle += difference.tail<kPoseCoefficientCount - 3>().mean();
  }
  evaluation.mean_position_error_mm = position / static_cast<double>(predicted_poses.size());
  evaluation.mean_angle_error = angle / static_cast<double>(predicted_poses.size());
  return evaluation;
}

}  // namespace handpose
