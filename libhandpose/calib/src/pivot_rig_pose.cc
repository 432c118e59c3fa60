#include "handpose/calib/pivot_rig_pose.h"

#include <numbers>
#include <string>

#include "handpose/core/error.h"

namespace handpose {

Eigen::Isometry3d PivotRigPose(double yaw_degrees, double pivot_distance_mm) {
  const Eigen::Vector3d pivot(0, 0, pivot_distance_mm);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose = Eigen::Translation3d(pivot) * Eigen::AngleAxisd(yaw_degrees * std::numbers::pi / 180, Eigen::Vector3d::UnitY()) *
         Eigen::Translation3d(-pivot);
  return pose;
}

double PresetRigYawDegrees(int camera) {
  CheckInput(camera >= 1 && camera <= 3, "PresetRigYawDegrees",
             "the preset rig has cameras 1 to 3, not " + std::to_string(camera));
  return camera == 1 ? 0.0 : (camera == 2 ? -45.0 : 45.0);
}

}  // namespace handpose
