// Cameras handpose knows by name, and the boundary with the NYU dataset's xyz convention.
//
// NYU (PrimeSense Carmine 1.09 / Kinect-like, 640x480): the dataset's published evaluation converts
// uvd to xyz with fx = 588.03, fy = -587.07, cx = 320, cy = 240, so its y axis points up. handpose's
// y points down, so its NYU camera has fy = +587.07 and NYU xyz differs from handpose xyz by the sign of
// y; NyuXyzFromCameraXyz / CameraXyzFromNyuXyz convert at that boundary (joint_xyz of joint_data.mat).
// Distances, hence every error metric, are the same in both.
//
// SR305 (Intel RealSense, as in ../shared/data/sr305): 640x480, depth unit 1/8 mm, principal point
// (313.683, 242.755), focal length 476.007 px.
#pragma once

#include <string>
#include <vector>

#include "handpose/core/camera.h"

namespace handpose {

CameraIntrinsics NyuCameraIntrinsics();
CameraIntrinsics Sr305CameraIntrinsics();

// Names accepted by CameraPreset: "nyu", "sr305".
std::vector<std::string> CameraPresetNames();
// A preset by name; throws Error listing the known names otherwise.
Camera CameraPreset(const std::string& name);
// A preset name, or else the path of a camera file (camera_file.h).
Camera LoadCamera(const std::string& preset_name_or_path);

// NYU's y-up xyz <-> handpose's y-down xyz (same units, same origin).
Eigen::Vector3d NyuXyzFromCameraXyz(const Eigen::Vector3d& xyz);
Eigen::Vector3d CameraXyzFromNyuXyz(const Eigen::Vector3d& nyu_xyz);

}  // namespace handpose
