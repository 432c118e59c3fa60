#include "handpose/model/reduced_pose.h"

#include <gtest/gtest.h>

#include "handpose/core/random.h"

namespace handpose {
namespace {

TEST(ReducedPose, TwentyThreeToFortyTwoToTwentyThreeRoundTrip) {
  Rng rng(23);
  for (int trial = 0; trial < 20; ++trial) {
    ReducedPose reduced;
    for (int i = 0; i < kReducedPoseCount; ++i) reduced[i] = rng.Uniform(-1, 1);
    PoseCoefficients fixed;
    for (int i = 0; i < kPoseCoefficientCount; ++i) fixed[i] = rng.Uniform(-0.2, 0.2);
    const PoseCoefficients full = ExpandReducedPose(reduced, fixed);
    EXPECT_LT((ReducePose(full) - reduced).cwiseAbs().maxCoeff(), 1e-15);
    // The removed coefficients keep their fixed values; the knuckles are coupled.
    EXPECT_EQ(full[coeff::kWristTheta], fixed[coeff::kWristTheta]);
    EXPECT_EQ(full[coeff::FingerTwist(2)], fixed[coeff::FingerTwist(2)]);
    EXPECT_EQ(full[coeff::FingerRootPhi(1)], fixed[coeff::FingerRootPhi(1)]);
    for (int f = 0; f < coeff::kFingerCount; ++f) {
      EXPECT_EQ(full[coeff::FingerKnuckleMid(f)], full[coeff::FingerKnuckleEnd(f)]);
    }
  }
}

TEST(ReducedPose, ReductionAveragesTheKnucklesAndDropsTheRest) {
  PoseCoefficients full = PoseCoefficients::Zero();
  full[coeff::FingerKnuckleMid(0)] = -1.0;
  full[coeff::FingerKnuckleEnd(0)] = -0.5;
  full[coeff::kThumbK2Phi] = 0.25;
  const ReducedPose reduced = ReducePose(full);
  EXPECT_DOUBLE_EQ(reduced[13], -0.75);
  EXPECT_DOUBLE_EQ(reduced[10], 0.25);
  // Distinct targets for the 23 values.
  std::array<int, kReducedPoseCount> map = ReducedPoseCoefficients();
  std::sort(map.begin(), map.end());
  EXPECT_EQ(std::adjacent_find(map.begin(), map.end()), map.end());
}

}  // namespace
}  // namespace handpose
