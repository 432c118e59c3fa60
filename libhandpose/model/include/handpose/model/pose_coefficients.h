// The 42 pose coefficients of the NYU hand model, in the dataset's order: hand position (3, mm, in
// the camera frame), hand orientation (3, a rotation vector), wrist theta/phi, the thumb (5), four
// fingers x (root theta/phi, theta/phi, knuckle mid/end) and five twists. Finger F0 is the little
// finger (LibHand's finger1), F3 the index (finger4). Angles are radians from the rest pose.
//
// Each coefficient has the bounds and weight of the soft bound term Phi(C) of the paper (Tompson et
// al. 2014, from the NYU fitting code; ../shared/data/libhand/coefficients.csv lists the same):
//   Phi(C) = sum_i w_i max(0, C_i - C_max_i, C_min_i - C_i).
// It is zero inside the bounds and grows linearly outside. The published fitting code multiplied its
// terms, 1 + Phi/10; handpose adds them (docs/model.md says why).
#pragma once

#include <array>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace handpose {

inline constexpr int kPoseCoefficientCount = 42;

using PoseCoefficients = Eigen::Matrix<double, kPoseCoefficientCount, 1>;

// Indices of the coefficients, in the order above.
namespace coeff {
inline constexpr int kPositionX = 0;
inline constexpr int kPositionY = 1;
inline constexpr int kPositionZ = 2;
inline constexpr int kOrientationX = 3;
inline constexpr int kOrientationY = 4;
inline constexpr int kOrientationZ = 5;
inline constexpr int kWristTheta = 6;
inline constexpr int kWristPhi = 7;
inline constexpr int kThumbTheta = 8;
inline constexpr int kThumbPhi = 9;
inline constexpr int kThumbK1Theta = 10;
inline constexpr int kThumbK1Phi = 11;
inline constexpr int kThumbK2Phi = 12;
// Finger f (0 = little ... 3 = index): first of its six coefficients.
constexpr int FingerRootTheta(int f) { return 13 + 6 * f; }
constexpr int FingerRootPhi(int f) { return 14 + 6 * f; }
constexpr int FingerTheta(int f) { return 15 + 6 * f; }
constexpr int FingerPhi(int f) { return 16 + 6 * f; }
constexpr int FingerKnuckleMid(int f) { return 17 + 6 * f; }
constexpr int FingerKnuckleEnd(int f) { return 18 + 6 * f; }
constexpr int FingerTwist(int f) { return 37 + f; }
inline constexpr int kThumbTwist = 41;
inline constexpr int kFingerCount = 4;
}  // namespace coeff

struct CoefficientInfo {
  std::string_view name;   // e.g. "F0_KNUCKLE_MID"
  double lower;            // C_min (radians; -inf for position)
  double upper;            // C_max
  double penalty_weight;   // w in Phi
};

const std::array<CoefficientInfo, kPoseCoefficientCount>& PoseCoefficientTable();

// Index of a coefficient by name, or -1.
int FindPoseCoefficient(std::string_view name);

// Phi(C) as above.
double BoundPenalty(const PoseCoefficients& coefficients);

// Throws Error(context: ...) if any coefficient is NaN or infinite.
void CheckPoseCoefficients(const PoseCoefficients& coefficients, const std::string& context);

}  // namespace handpose
