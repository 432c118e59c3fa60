#include "handpose/fit/evaluate_fit.h"

#include <algorithm>
#include <array>
#include <string_view>
#include <cmath>

#include "handpose/core/dataset_layout.h"
#include "handpose/core/error.h"
#include "handpose/core/nyu_joints.h"
#include "handpose/core/nyu_mat_files.h"
#include "handpose/model/pose_file.h"

namespace handpose {
namespace {

// The part of the hand (an index into kHandParts) a NYU joint belongs to, from its name's prefix.
constexpr std::array<std::pair<std::string_view, std::string_view>, 6> kHandParts = {
    {{"F1_", "little"}, {"F2_", "ring"}, {"F3_", "middle"}, {"F4_", "index"}, {"TH_", "thumb"}, {"PALM", "palm"}}};

std::size_t HandPartOf(const std::string& joint_name) {
  for (std::size_t p = 0; p < kHandParts.size(); ++p) {
    if (joint_name.rfind(kHandParts[p].first, 0) == 0) return p;
  }
  throw Error("NYU joint " + joint_name + " belongs to no part of the hand");
}

}  // namespace

nlohmann::json FitEvaluation::ToJson() const {
  nlohmann::json part_errors = nlohmann::json::object();
  for (const auto& [part, error] : part_errors_mm) part_errors[part] = error;
  return {{"frames", frames},
          {"mean_error_mm", mean_error_mm},
          {"mean_evaluation_error_mm", mean_evaluation_error_mm},
          {"share_over_10mm", share_over_10mm},
          {"max_frame_error_mm", max_frame_error_mm},
          {"mean_position_error_mm", mean_position_error_mm},
          {"mean_angle_error", mean_angle_error},
          {"part_errors_mm", part_errors},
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
  std::array<double, kHandParts.size()> part_sums{};
  std::array<int, kHandParts.size()> part_counts{};
  std::array<std::size_t, kNyuJointCount> part_of_joint{};
  for (int j = 0; j < kNyuJointCount; ++j) part_of_joint[j] = HandPartOf(NyuJointNames()[static_cast<std::size_t>(j)]);
  for (std::size_t f = 0; f < b.size(); ++f) {
    double frame_sum = 0;
    for (int j = 0; j < kNyuJointCount; ++j) {
      const double error = (a[f].row(j) - b[f].row(j)).norm();
      frame_sum += error;
      part_sums[part_of_joint[j]] += error;
      ++part_counts[part_of_joint[j]];
    }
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
  for (std::size_t p = 0; p < kHandParts.size(); ++p) {
    evaluation.part_errors_mm.emplace_back(std::string(kHandParts[p].second), part_sums[p] / std::max(1, part_counts[p]));
  }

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
