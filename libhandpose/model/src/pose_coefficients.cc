#include "handpose/model/pose_coefficients.h"

#include <cmath>
#include <limits>

#include "handpose/core/error.h"

namespace handpose {

const std::array<CoefficientInfo, kPoseCoefficientCount>& PoseCoefficientTable() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kPi = 3.14159;
  // Bounds and weights of the NYU fitting code (hand_model.cpp of jonathantompson/ModelFit).
  static const std::array<CoefficientInfo, kPoseCoefficientCount> table = {{
      {"HAND_POS_X", -kInf, kInf, 0},          {"HAND_POS_Y", -kInf, kInf, 0},
      {"HAND_POS_Z", -kInf, kInf, 0},          {"HAND_ORIENT_X", -kPi, kPi, 0},
      {"HAND_ORIENT_Y", -kPi, kPi, 0},         {"HAND_ORIENT_Z", -kPi, kPi, 0},
      {"WRIST_THETA", -0.903, 0.905, 100},     {"WRIST_PHI", -1.580, 1.580, 100},
      {"THUMB_THETA", -0.523, 0.550, 100},     {"THUMB_PHI", -0.523, 0.580, 100},
      {"THUMB_K1_THETA", -0.633, 0.700, 100},  {"THUMB_K1_PHI", -1.253, 0.750, 100},
      {"THUMB_K2_PHI", -1.733, 0.500, 100},
      {"F0_ROOT_THETA", -0.300, 0.300, 100},   {"F0_ROOT_PHI", -0.300, 0.300, 100},
      {"F0_THETA", -0.800, 0.600, 100},        {"F0_PHI", -1.443, 0.670, 100},
      {"F0_KNUCKLE_MID", -1.400, 0.560, 100},  {"F0_KNUCKLE_END", -1.500, 0.560, 100},
      {"F1_ROOT_THETA", -0.300, 0.300, 100},   {"F1_ROOT_PHI", -0.300, 0.300, 100},
      {"F1_THETA", -0.800, 0.600, 100},        {"F1_PHI", -1.443, 0.670, 100},
      {"F1_KNUCKLE_MID", -1.400, 0.560, 100},  {"F1_KNUCKLE_END", -1.500, 0.560, 100},
      {"F2_ROOT_THETA", -0.300, 0.300, 100},   {"F2_ROOT_PHI", -0.300, 0.300, 100},
      {"F2_THETA", -0.800, 0.600, 100},        {"F2_PHI", -1.443, 0.670, 100},
      {"F2_KNUCKLE_MID", -1.400, 0.560, 100},  {"F2_KNUCKLE_END", -1.500, 0.560, 100},
      {"F3_ROOT_THETA", -0.300, 0.300, 100},   {"F3_ROOT_PHI", -0.300, 0.300, 100},
      {"F3_THETA", -0.800, 0.600, 100},        {"F3_PHI", -1.443, 0.670, 100},
      {"F3_KNUCKLE_MID", -1.400, 0.560, 100},  {"F3_KNUCKLE_END", -1.500, 0.560, 100},
      {"F0_TWIST", -0.300, 0.300, 100},        {"F1_TWIST", -0.400, 0.300, 100},
      {"F2_TWIST", -0.300, 0.300, 100},        {"F3_TWIST", -0.300, 0.300, 100},
      {"THUMB_TWIST", -0.300, 0.300, 100},
  }};
  return table;
}

int FindPoseCoefficient(std::string_view name) {
  const auto& table = PoseCoefficientTable();
  for (int i = 0; i < kPoseCoefficientCount; ++i) {
    if (table[static_cast<std::size_t>(i)].name == name) return i;
  }
  return -1;
}

double BoundPenalty(const PoseCoefficients& coefficients) {
  double penalty = 0;
  const auto& table = PoseCoefficientTable();
  for (int i = 0; i < kPoseCoefficientCount; ++i) {
    const CoefficientInfo& info = table[static_cast<std::size_t>(i)];
    const double c = coefficients[i];
    const double excess = c > info.upper ? c - info.upper : (c < info.lower ? info.lower - c : 0.0);
    penalty += info.penalty_weight * excess;
  }
  return penalty;
}

void CheckPoseCoefficients(const PoseCoefficients& coefficients, const std::string& context) {
  for (int i = 0; i < kPoseCoefficientCount; ++i) {
    if (!std::isfinite(coefficients[i])) {
      throw Error(context + ": coefficient " + std::to_string(i) + " (" +
                  std::string(PoseCoefficientTable()[static_cast<std::size_t>(i)].name) + ") is not a finite number");
    }
  }
}

}  // namespace handpose
