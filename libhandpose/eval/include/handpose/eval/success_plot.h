// The success-rate plot of the NYU literature: for each method, the fraction of frames whose worst
// joint is within a threshold, against the threshold. Methods evaluated in 3D (mm) and UV-only ones
// (px) get a panel each, side by side.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "handpose/eval/joint_errors.h"

namespace handpose {

struct NamedJointErrors {
  std::string name;
  JointErrors errors;
};

// An 8-bit BGR image of the curves.
cv::Mat DrawSuccessPlot(const std::vector<NamedJointErrors>& methods);

// Draws the plot and writes it as PNG, atomically.
void WriteSuccessPlot(const std::filesystem::path& path, const std::vector<NamedJointErrors>& methods);

}  // namespace handpose
