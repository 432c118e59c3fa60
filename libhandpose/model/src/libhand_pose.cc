#include "handpose/model/libhand_pose.h"

#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <optional>

#include <Eigen/LU>
#include <opencv2/core.hpp>

#include "handpose/core/error.h"

namespace handpose {
namespace {

// For each LibHand joint, the coefficient holding its bend, side and twist (-1: none).
const std::map<std::string, std::array<int, 3>>& JointCoefficients() {
  static const std::map<std::string, std::array<int, 3>> table = [] {
    std::map<std::string, std::array<int, 3>> t;
    t["root"] = {-1, -1, -1};
    t["metacarpals"] = {-1, -1, -1};
    t["carpals"] = {coeff::kWristPhi, coeff::kWristTheta, -1};
    t["finger5joint1"] = {coeff::kThumbPhi, coeff::kThumbTheta, coeff::kThumbTwist};
    t["finger5joint2"] = {coeff::kThumbK1Phi, coeff::kThumbK1Theta, -1};
    t["finger5joint3"] = {coeff::kThumbK2Phi, -1, -1};
    const char* roots[coeff::kFingerCount] = {"Bone", "Bone.001", "Bone.002", "Bone.003"};
    for (int f = 0; f < coeff::kFingerCount; ++f) {
      const std::string finger = "finger" + std::to_string(f + 1);
      t[roots[f]] = {coeff::FingerRootPhi(f), coeff::FingerRootTheta(f), -1};
      t[finger + "joint1"] = {coeff::FingerPhi(f), coeff::FingerTheta(f), coeff::FingerTwist(f)};
      t[finger + "joint2"] = {coeff::FingerKnuckleMid(f), -1, -1};
      t[finger + "joint3"] = {coeff::FingerKnuckleEnd(f), -1, -1};
    }
    return t;
  }();
  return table;
}

// Whether text is a YAML pose file of the shape LibHand writes: the "%YAML:1.0" line, then only
// lines of a name, a colon and either nothing (a section) or a flow sequence of numbers, which may
// continue over the next lines, and '#' comments. OpenCV 4.6's YAML parser never returns on some
// malformed files (a flow sequence holding "key: value" over two lines, found by fuzzing), so it is
// given nothing else. Returns what is wrong, or an empty string.
std::string LibHandYamlProblem(const std::string& text) {
  std::size_t line_start = 0, line_number = 0;
  bool header = false, in_sequence = false;
  const auto numbers_only = [](const std::string& part) {
    return part.find_first_not_of("0123456789.,+-eE \t") == std::string::npos;
  };
  while (line_start <= text.size()) {
    std::size_t line_end = text.find('\n', line_start);
    if (line_end == std::string::npos) line_end = text.size();
    std::string line = text.substr(line_start, line_end - line_start);
    line_start = line_end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = "line " + std::to_string(line_number) + ": ";
    if (!header) {
      if (line != "%YAML:1.0" && line != "%YAML 1.0") return where + "the first line must be %YAML:1.0";
      header = true;
      continue;
    }
    std::string rest;
    if (in_sequence) {
      rest = line.substr(first);
    } else {
      std::size_t name_end = first;
      while (name_end < line.size() && (std::isalnum(static_cast<unsigned char>(line[name_end])) != 0 ||
                                        line[name_end] == '_' || line[name_end] == '.')) {
        ++name_end;
      }
      const std::size_t colon = line.find_first_not_of(" \t", name_end);
      if (name_end == first || colon == std::string::npos || line[colon] != ':') return where + "expected a name and a colon";
      const std::size_t value = line.find_first_not_of(" \t", colon + 1);
      if (value == std::string::npos) continue;  // a section
      if (line[value] != '[') return where + "a value must be a [ ... ] list of numbers";
      rest = line.substr(value + 1);
      in_sequence = true;
    }
    const std::size_t close = rest.find(']');
    if (close != std::string::npos) {
      if (rest.find_first_not_of(" \t", close + 1) != std::string::npos) return where + "text after ']'";
      rest.resize(close);
      in_sequence = false;
    }
    if (!numbers_only(rest)) return where + "a list may hold only numbers";
  }
  if (!header) return "the first line must be %YAML:1.0";
  if (in_sequence) return "a [ list is not closed";
  return "";
}

std::optional<std::vector<double>> ReadNumbers(const cv::FileNode& node) {
  if (!node.isSeq()) return std::nullopt;
  std::vector<double> values;
  for (const cv::FileNode& item : node) {
    if (!item.isReal() && !item.isInt()) return std::nullopt;
    values.push_back(static_cast<double>(item));
  }
  return values;
}

// The pose of an open file; OpenCV's parser may throw from any node access.
LibHandPose ParsePose(const cv::FileStorage& storage, const std::filesystem::path& path) {
  LibHandPose pose;
  const cv::FileNode joints = storage["hand_joints"];
  if (joints.empty() || !joints.isMap()) ThrowFileError(path, "has no hand_joints section");
  for (const cv::FileNode& joint : joints) {
    const std::string name = joint.name();
    std::string canonical = name;
    if (canonical.rfind("Bone_", 0) == 0) canonical[4] = '.';
    if (JointCoefficients().count(canonical) == 0) ThrowFileError(path, "unknown joint '" + name + "' in hand_joints");
    const auto values = ReadNumbers(joint);
    if (!values || values->size() != 3 || !std::isfinite((*values)[0]) || !std::isfinite((*values)[1]) ||
        !std::isfinite((*values)[2])) {
      ThrowFileError(path, "joint '" + name + "' must hold three finite angles (bend, side, twist)");
    }
    pose.joints[canonical] = Eigen::Vector3d((*values)[0], (*values)[1], (*values)[2]);
  }
  const cv::FileNode rotation = storage["rotation"];
  if (!rotation.empty()) {
    const auto values = ReadNumbers(rotation);
    if (!values || values->size() != 9) ThrowFileError(path, "'rotation' must hold nine numbers (3x3, row-major)");
    for (int i = 0; i < 9; ++i) pose.rotation(i / 3, i % 3) = (*values)[static_cast<std::size_t>(i)];
    const bool rotation_matrix = pose.rotation.allFinite() &&
                                 (pose.rotation.transpose() * pose.rotation - Eigen::Matrix3d::Identity()).norm() < 1e-3 &&
                                 pose.rotation.determinant() > 0;
    if (!rotation_matrix) ThrowFileError(path, "'rotation' is not a rotation matrix");
  }
  return pose;
}

}  // namespace

LibHandPose ReadLibHandPose(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) ThrowFileError(path, "no such file");
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) ThrowFileError(path, "cannot be read");
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (text.rfind("<?xml", 0) != 0) {
    const std::string problem = LibHandYamlProblem(text);
    if (!problem.empty()) ThrowFileError(path, "not a LibHand pose file: " + problem);
  }
  try {
    cv::FileStorage storage;
    if (!storage.open(path.string(), cv::FileStorage::READ)) ThrowFileError(path, "not a readable OpenCV YAML/XML file");
    return ParsePose(storage, path);
  } catch (const Error&) {
    throw;
  } catch (const cv::Exception& e) {
    ThrowFileError(path, std::string("not a readable OpenCV YAML/XML file: ") + e.err);
  } catch (const std::exception& e) {
    ThrowFileError(path, std::string("not a readable OpenCV YAML/XML file: ") + e.what());
  }
}

LibHandPoseCoefficients LibHandPoseToCoefficients(const LibHandPose& pose, const PoseCoefficients& base) {
  LibHandPoseCoefficients result{base, {}};
  static const char* kComponents[3] = {"bend", "side", "twist"};
  for (const auto& [joint, angles] : pose.joints) {
    const std::array<int, 3>& targets = JointCoefficients().at(joint);
    for (int c = 0; c < 3; ++c) {
      if (targets[static_cast<std::size_t>(c)] >= 0) {
        result.coefficients[targets[static_cast<std::size_t>(c)]] = angles[c];
      } else if (angles[c] != 0) {
        result.dropped.push_back({joint, kComponents[c], angles[c]});
      }
    }
  }
  return result;
}

}  // namespace handpose
