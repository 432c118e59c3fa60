#include "handpose/model/reduced_pose.h"

namespace handpose {

const std::array<int, kReducedPoseCount>& ReducedPoseCoefficients() {
  static const std::array<int, kReducedPoseCount> map = [] {
    std::array<int, kReducedPoseCount> m{};
    int r = 0;
    for (int i = coeff::kPositionX; i <= coeff::kOrientationZ; ++i) m[static_cast<std::size_t>(r++)] = i;
    for (int i = coeff::kThumbTheta; i <= coeff::kThumbK2Phi; ++i) m[static_cast<std::size_t>(r++)] = i;
    for (int f = 0; f < coeff::kFingerCount; ++f) {
      m[static_cast<std::size_t>(r++)] = coeff::FingerTheta(f);
      m[static_cast<std::size_t>(r++)] = coeff::FingerPhi(f);
      m[static_cast<std::size_t>(r++)] = coeff::FingerKnuckleMid(f);
    }
    return m;
  }();
  return map;
}

PoseCoefficients ExpandReducedPose(const ReducedPose& reduced, const PoseCoefficients& fixed) {
  PoseCoefficients full;
  ExpandReducedPose(reduced.data(), fixed, full.data());
  return full;
}

ReducedPose ReducePose(const PoseCoefficients& full) {
  ReducedPose reduced;
  const auto& map = ReducedPoseCoefficients();
  for (int r = 0; r < kReducedPoseCount; ++r) reduced[r] = full[map[static_cast<std::size_t>(r)]];
  for (int f = 0; f < coeff::kFingerCount; ++f) {
    reduced[11 + 3 * f + 2] = 0.5 * (full[coeff::FingerKnuckleMid(f)] + full[coeff::FingerKnuckleEnd(f)]);
  }
  return reduced;
}

}  // namespace handpose
