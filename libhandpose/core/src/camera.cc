#include "handpose/core/camera.h"

#include <cmath>

#include "handpose/core/error.h"

namespace handpose {

void CameraIntrinsics::Check() const {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0; };
  CheckInput(positive(fx) && positive(fy), "camera", "focal lengths fx, fy must be finite and positive");
  CheckInput(std::isfinite(cx) && std::isfinite(cy), "camera", "principal point cx, cy must be finite");
  CheckInput(width > 0 && height > 0, "camera", "image width and height must be positive");
  CheckInput(positive(depth_unit_mm), "camera", "depth_unit_mm must be finite and positive");
}

void Camera::Check() const {
  intrinsics.Check();
  const Eigen::Matrix3d r = camera_to_reference.linear();
  CheckInput(camera_to_reference.matrix().allFinite(), "camera " + name, "extrinsics must be finite");
  CheckInput((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-6 && r.determinant() > 0,
             "camera " + name, "extrinsic rotation must be orthonormal with determinant +1");
}

Eigen::Vector3d UvdToXyz(const CameraIntrinsics& camera, const Eigen::Vector3d& uvd) {
  const double z = uvd.z();
  return {(uvd.x() - camera.cx) * z / camera.fx, (uvd.y() - camera.cy) * z / camera.fy, z};
}

Eigen::Vector3d XyzToUvd(const CameraIntrinsics& camera, const Eigen::Vector3d& xyz) {
  const double z = xyz.z();
  return {camera.fx * xyz.x() / z + camera.cx, camera.fy * xyz.y() / z + camera.cy, z};
}

}  // namespace handpose
