// How close fitted labels are to the truth of a synthetic dataset: the mean 3D distance of the 36
// keypoints (and of the 14 the NYU evaluation uses) between two joint_data.mat files, the share of
// frames whose mean exceeds 10 mm, and the mean coefficient error (position in mm, angles in radians)
// between two coefficients.txt files, and the mean error of each part of the hand.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace handpose {

struct FitEvaluation {
  int frames = 0;
  double mean_error_mm = 0;            // 36 keypoints
  double mean_evaluation_error_mm = 0; // the 14 evaluation keypoints
  double share_over_10mm = 0;          // frames whose 36-keypoint mean exceeds 10 mm
  double max_frame_error_mm = 0;
  double mean_position_error_mm = 0;   // coefficients 0-2 (mean absolute)
  double mean_angle_error = 0;         // coefficients 3-41 (mean absolute, radians)
  std::vector<double> frame_errors_mm;
  // Mean error of the keypoints of each part of the hand (the NYU names' prefixes: "little" F1,
  // "ring" F2, "middle" F3, "index" F4, "thumb" TH, "palm" PALM), in that order: where the error is.
  std::vector<std::pair<std::string, double>> part_errors_mm;

  nlohmann::json ToJson() const;
};

// truth and prediction are dataset folders (joint_data.mat and coefficients.txt each); camera is the
// 1-based view of joint_data.mat compared. The prediction may cover the first frames only.
FitEvaluation EvaluateFit(const std::filesystem::path& truth, const std::filesystem::path& prediction, int camera = 1);

}  // namespace handpose
