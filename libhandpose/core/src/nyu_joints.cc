#include "handpose/core/nyu_joints.h"

namespace handpose {

const std::array<int, kNyuEvaluationJointCount>& NyuEvaluationJointIndices() {
  static const std::array<int, kNyuEvaluationJointCount> indices = {0, 3, 6, 9, 12, 15, 18, 21, 24, 25, 27, 30, 31, 32};
  return indices;
}

const std::vector<std::string>& NyuJointNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> result;
    for (const char* finger : {"F1", "F2", "F3", "F4", "TH"}) {
      for (const char* knuckle : {"KNU3_A", "KNU3_B", "KNU2_A", "KNU2_B", "KNU1_A", "KNU1_B"}) {
        result.push_back(std::string(finger) + "_" + knuckle);
      }
    }
    for (int palm = 1; palm <= 6; ++palm) result.push_back("PALM_" + std::to_string(palm));
    return result;
  }();
  return names;
}

std::vector<std::string> NyuEvaluationJointNames() {
  std::vector<std::string> names;
  for (int index : NyuEvaluationJointIndices()) names.push_back(NyuJointNames()[static_cast<std::size_t>(index)]);
  return names;
}

}  // namespace handpose
