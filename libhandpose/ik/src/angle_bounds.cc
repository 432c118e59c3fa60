#include "handpose/ik/angle_bounds.h"

#include <algorithm>
#include <limits>

#include "handpose/model/reduced_pose.h"

namespace handpose {

int CoefficientOfParameter(bool reduced, int parameter) {
  return reduced ? ReducedPoseCoefficients()[static_cast<std::size_t>(parameter)] : parameter;
}

PoseCoefficients ClampAnglesToBounds(const PoseCoefficients& coefficients) {
  PoseCoefficients clamped = coefficients;
  const auto& table = PoseCoefficientTable();
  for (int i = coeff::kWristTheta; i < kPoseCoefficientCount; ++i) {
    const CoefficientInfo& info = table[static_cast<std::size_t>(i)];
    clamped[i] = std::clamp(clamped[i], info.lower, info.upper);
  }
  return clamped;
}

void AngleBoundsOfParameters(bool reduced, Eigen::VectorXd& lower, Eigen::VectorXd& upper) {
  const int count = reduced ? kReducedPoseCount : kPoseCoefficientCount;
  lower.setConstant(count, -std::numeric_limits<double>::infinity());
  upper.setConstant(count, std::numeric_limits<double>::infinity());
  const auto& table = PoseCoefficientTable();
  for (int p = 0; p < count; ++p) {
    const int i = CoefficientOfParameter(reduced, p);
    if (i < coeff::kWristTheta) continue;
    lower[p] = table[static_cast<std::size_t>(i)].lower;
    upper[p] = table[static_cast<std::size_t>(i)].upper;
  }
}

}  // namespace handpose
