// Coefficient files: one pose a line, the 42 coefficients in the order of pose_coefficients.h
// (coefficients.csv), white-space separated; '#' starts a comment line. docs/formats.md.
#pragma once

#include <filesystem>
#include <vector>

#include "handpose/model/pose_coefficients.h"

namespace handpose {

// Throws Error naming the file and line for a wrong count or a value that is not a finite number.
std::vector<PoseCoefficients> ReadPoseFile(const std::filesystem::path& path);
void WritePoseFile(const std::filesystem::path& path, const std::vector<PoseCoefficients>& poses);

}  // namespace handpose
