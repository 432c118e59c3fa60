#include "handpose/core/joints_text.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/plausible_coordinate.h"

namespace handpose {

JointFrames ReadJointsText(const std::filesystem::path& path, int num_joints) {
  CheckInput(num_joints > 0, path.string(), "num_joints must be positive");
  const std::string text = ReadFileText(path);
  JointFrames frames;
  std::vector<double> values;
  std::size_t line_start = 0;
  int line_number = 0;
  while (line_start < text.size()) {
    std::size_t line_end = text.find('\n', line_start);
    if (line_end == std::string::npos) line_end = text.size();
    ++line_number;
    const std::string_view line(text.data() + line_start, line_end - line_start);
    line_start = line_end + 1;

    values.clear();
    std::size_t pos = 0;
    while (pos < line.size()) {
      while (pos < line.size() && std::isspace(static_cast<unsigned char>(line[pos]))) ++pos;
      if (pos >= line.size()) break;
      std::size_t end = pos;
      while (end < line.size() && !std::isspace(static_cast<unsigned char>(line[end]))) ++end;
      double value = 0;
      const auto [ptr, ec] = std::from_chars(line.data() + pos, line.data() + end, value);
      if (ec != std::errc() || ptr != line.data() + end || !std::isfinite(value)) {
        ThrowFileError(path, "line " + std::to_string(line_number) + ": '" + std::string(line.substr(pos, end - pos)) +
                                 "' is not a finite number");
      }
      if (!IsPlausibleCoordinate(value)) {
        ThrowFileError(path, "line " + std::to_string(line_number) + ": '" + std::string(line.substr(pos, end - pos)) +
                                 "' is beyond any keypoint's coordinate (at most 1e6 px or mm)");
      }
      values.push_back(value);
      pos = end;
    }
    if (values.empty()) continue;
    if (values.size() != static_cast<std::size_t>(3 * num_joints)) {
      ThrowFileError(path, "line " + std::to_string(line_number) + " has " + std::to_string(values.size()) +
                               " numbers, expected " + std::to_string(3 * num_joints) + " (" +
                               std::to_string(num_joints) + " joints x u v d)");
    }
    frames.push_back(Eigen::Map<const JointFrame>(values.data(), num_joints, 3));
  }
  if (frames.empty()) ThrowFileError(path, "holds no frames");
  return frames;
}

void WriteJointsText(const std::filesystem::path& path, const JointFrames& frames) {
  std::string text;
  char number[64];
  for (const JointFrame& frame : frames) {
    for (Eigen::Index j = 0; j < frame.rows(); ++j) {
      for (int c = 0; c < 3; ++c) {
        std::snprintf(number, sizeof(number), "%.3f ", frame(j, c));
        text += number;
      }
    }
    if (!text.empty() && text.back() == ' ') text.back() = '\n';
  }
  WriteFileAtomically(path, text);
}

}  // namespace handpose
