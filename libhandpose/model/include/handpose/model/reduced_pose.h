// The 23-DOF reduction of the pose used for real-time inverse kinematics (paper section 6): the five
// twists, the wrist and the four finger roots are removed (held at fixed values, the rest pose by
// default) and each finger's last two knuckles are coupled into one curl angle (KNUCKLE_MID =
// KNUCKLE_END = curl, as the published real-time code does). The 23 values, in order:
//   0-2 position (mm), 3-5 orientation (rotation vector), 6-10 thumb (THUMB_THETA, THUMB_PHI,
//   THUMB_K1_THETA, THUMB_K1_PHI, THUMB_K2_PHI), then for fingers F0..F3: THETA, PHI, CURL.
#pragma once

#include <array>

#include <Eigen/Core>

#include "handpose/model/pose_coefficients.h"

namespace handpose {

inline constexpr int kReducedPoseCount = 23;
using ReducedPose = Eigen::Matrix<double, kReducedPoseCount, 1>;

// For each reduced value, the full coefficient it sets (the curl's first one: KNUCKLE_MID).
const std::array<int, kReducedPoseCount>& ReducedPoseCoefficients();

// Full coefficients from reduced ones; the removed coefficients are taken from `fixed`.
template <typename T>
void ExpandReducedPose(const T* reduced, const PoseCoefficients& fixed, T* full) {
  for (int i = 0; i < kPoseCoefficientCount; ++i) full[i] = T(fixed[i]);
  const auto& map = ReducedPoseCoefficients();
  for (int r = 0; r < kReducedPoseCount; ++r) full[map[static_cast<std::size_t>(r)]] = reduced[r];
  for (int f = 0; f < coeff::kFingerCount; ++f) {
    full[coeff::FingerKnuckleEnd(f)] = full[coeff::FingerKnuckleMid(f)];
  }
}

PoseCoefficients ExpandReducedPose(const ReducedPose& reduced, const PoseCoefficients& fixed = PoseCoefficients::Zero());

// Reduced values of full coefficients (the curl is the mean of the two knuckles).
ReducedPose ReducePose(const PoseCoefficients& full);

}  // namespace handpose
