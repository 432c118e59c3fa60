#include "handpose/convnet/palm_facing.h"

#include <algorithm>

#include <Eigen/Geometry>

#include "handpose/core/error.h"

namespace handpose {

std::optional<double> PalmFacing(const std::vector<std::string>& names, const std::vector<Eigen::Vector3d>& keypoints_xyz) {
  CheckInput(names.size() == keypoints_xyz.size(), "PalmFacing", "one position per keypoint name is needed");
  const auto find = [&](const char* name) -> const Eigen::Vector3d* {
    const auto found = std::find(names.begin(), names.end(), name);
    return found == names.end() ? nullptr : &keypoints_xyz[static_cast<std::size_t>(found - names.begin())];
  };
  const Eigen::Vector3d *wrist_a = find("PALM_1"), *wrist_b = find("PALM_2"), *centre = find("PALM_3");
  if (wrist_a == nullptr || wrist_b == nullptr || centre == nullptr) return std::nullopt;
  // For a right hand this normal points out of the palm (the test checks it on the default hand);
  // a left hand's labels mirror it.
  const Eigen::Vector3d normal = (*wrist_a - *centre).cross(*wrist_b - *centre);
  const Eigen::Vector3d to_camera = -(*wrist_a + *wrist_b + *centre) / 3.0;
  if (normal.norm() < 1e-9 || to_camera.norm() < 1e-9) return std::nullopt;
  return normal.normalized().dot(to_camera.normalized());
}

}  // namespace handpose
