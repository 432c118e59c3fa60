#include "handpose/model/mirror_pose_coefficients.h"

namespace handpose {

PoseCoefficients MirrorPoseCoefficients(const PoseCoefficients& coefficients) {
  PoseCoefficients mirrored = coefficients;
  mirrored[coeff::kPositionX] = -coefficients[coeff::kPositionX];
  mirrored[coeff::kOrientationY] = -coefficients[coeff::kOrientationY];
  mirrored[coeff::kOrientationZ] = -coefficients[coeff::kOrientationZ];
  return mirrored;
}

}  // namespace handpose
