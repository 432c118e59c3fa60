// A depth camera: pinhole intrinsics with its depth unit, and extrinsics placing it relative to the
// reference camera of a multi-camera rig (camera 1 of a dataset). Conventions: millimetres; camera
// frame x right, y down, z forward; pixel centres at integer (u, v); d is z-depth in millimetres.
//   u = fx x / z + cx,   v = fy y / z + cy,   d = z.
#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace handpose {

// The largest image side a camera may have (pixels).
inline constexpr int kMaxImageSide = 16384;

struct CameraIntrinsics {
  // Focal lengths in pixels. Positive: handpose's y axis points down like v.
  double fx = 0;
  double fy = 0;
  // Principal point in pixels.
  double cx = 0;
  double cy = 0;
  // Image size in pixels.
  int width = 0;
  int height = 0;
  // Millimetres per raw depth count of the sensor (1 for NYU/PrimeSense, 0.125 for the SR305).
  double depth_unit_mm = 1.0;

  // Throws Error unless every field is finite, positive and within bounds no depth camera reaches.
  void Check() const;
  bool Contains(double u, double v) const { return u >= -0.5 && v >= -0.5 && u < width - 0.5 && v < height - 0.5; }
};

struct Camera {
  // A short name (e.g. "nyu", "camera2"), used in messages and files.
  std::string name;
  CameraIntrinsics intrinsics;
  // Rigid transform from this camera's frame to the reference camera's frame (mm).
  Eigen::Isometry3d camera_to_reference = Eigen::Isometry3d::Identity();

  void Check() const;
};

// Back-projects (u, v, d) to camera-frame (x, y, z) in millimetres.
Eigen::Vector3d UvdToXyz(const CameraIntrinsics& camera, const Eigen::Vector3d& uvd);
// Projects camera-frame (x, y, z), z > 0, to (u, v, d).
Eigen::Vector3d XyzToUvd(const CameraIntrinsics& camera, const Eigen::Vector3d& xyz);

}  // namespace handpose
