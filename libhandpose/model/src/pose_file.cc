#include "handpose/model/pose_file.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/plausible_coordinate.h"

namespace handpose {

std::vector<PoseCoefficients> ReadPoseFile(const std::filesystem::path& path) {
  std::istringstream text(ReadFileText(path));
  std::vector<PoseCoefficients> poses;
  std::string line;
  int line_number = 0;
  while (std::getline(text, line)) {
    ++line_number;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    std::vector<double> values;
    for (std::string field; fields >> field;) {
      char* end = nullptr;
      const double value = std::strtod(field.c_str(), &end);
      if (*end != '\0' || !std::isfinite(value)) {
        ThrowFileError(path, "line " + std::to_string(line_number) + ": '" + field + "' is not a finite number");
      }
      if (!IsPlausibleCoordinate(value)) {
        ThrowFileError(path, "line " + std::to_string(line_number) + ": '" + field + "' is beyond any pose coefficient (1e6)");
      }
      values.push_back(value);
    }
    if (values.size() != static_cast<std::size_t>(kPoseCoefficientCount)) {
      ThrowFileError(path, "line " + std::to_string(line_number) + " has " + std::to_string(values.size()) +
                               " numbers, expected " + std::to_string(kPoseCoefficientCount) + " pose coefficients");
    }
    poses.push_back(Eigen::Map<const PoseCoefficients>(values.data()));
  }
  if (poses.empty()) ThrowFileError(path, "holds no poses");
  return poses;
}

void WritePoseFile(const std::filesystem::path& path, const std::vector<PoseCoefficients>& poses) {
  std::string text;
  char number[32];
  for (const PoseCoefficients& pose : poses) {
    CheckPoseCoefficients(pose, path.string());
    for (int i = 0; i < kPoseCoefficientCount; ++i) {
      std::snprintf(number, sizeof(number), i == 0 ? "%.9g" : " %.9g", pose[i]);
      text += number;
    }
    text += "\n";
  }
  WriteFileAtomically(path, text);
}

}  // namespace handpose
