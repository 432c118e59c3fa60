#include "handpose/core/camera.h"

#include <cmath>
#include <string>

#include "handpose/core/error.h"

namespace handpose {

void CameraIntrinsics::Check() const {
  // Bounds far beyond any depth camera, so that a damaged file's number is an error here rather than
  // an image allocation of gigabytes or a projection to infinity later.
  const auto in = [](double x, double low, double high) { return std::isfinite(x) && x > low && x <= high; };
  CheckInput(in(fx, 0, 1e6) && in(fy, 0, 1e6), "camera", "focal lengths fx, fy must lie in (0, 1e6] px");
  CheckInput(std::isfinite(cx) && std::isfinite(cy) && std::abs(cx) <= 1e6 && std::abs(cy) <= 1e6, "camera",
             "principal point cx, cy must be finite and within 1e6 px");
  CheckInput(width > 0 && height > 0 && width <= kMaxImageSide && height <= kMaxImageSide, "camera",
             "image width and height must lie in [1, " + std::to_string(kMaxImageSide) + "]");
  CheckInput(in(depth_unit_mm, 0, 1000), "camera", "depth_unit_mm must lie in (0, 1000]");
}

void Camera::Check() const {
  intrinsics.Check();
  const Eigen::Matrix3d r = camera_to_reference.linear();
  CheckInput(camera_to_reference.matrix().allFinite() && camera_to_reference.translation().norm() <= 1e6, "camera " + name,
             "extrinsics must be finite, the translation within 1e6 mm");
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
