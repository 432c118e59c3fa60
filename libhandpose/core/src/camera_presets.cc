#include "handpose/core/camera_presets.h"

#include <filesystem>

#include "handpose/core/camera_file.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

std::string KnownPresets() {
  std::string known;
  for (const std::string& preset : CameraPresetNames()) known += (known.empty() ? "" : ", ") + preset;
  return known;
}

}  // namespace

CameraIntrinsics NyuCameraIntrinsics() {
  CameraIntrinsics camera;
  camera.fx = 588.03;
  camera.fy = 587.07;
  camera.cx = 320;
  camera.cy = 240;
  camera.width = 640;
  camera.height = 480;
  camera.depth_unit_mm = 1.0;
  return camera;
}

CameraIntrinsics Sr305CameraIntrinsics() {
  CameraIntrinsics camera;
  camera.fx = 476.007;
  camera.fy = 476.007;
  camera.cx = 313.683;
  camera.cy = 242.755;
  camera.width = 640;
  camera.height = 480;
  camera.depth_unit_mm = 0.125;
  return camera;
}

std::vector<std::string> CameraPresetNames() { return {"nyu", "sr305"}; }

Camera CameraPreset(const std::string& name) {
  Camera camera;
  camera.name = name;
  if (name == "nyu") {
    camera.intrinsics = NyuCameraIntrinsics();
  } else if (name == "sr305") {
    camera.intrinsics = Sr305CameraIntrinsics();
  } else {
    throw Error("unknown camera preset '" + name + "' (known: " + KnownPresets() + ")");
  }
  return camera;
}

Camera LoadCamera(const std::string& preset_name_or_path) {
  for (const std::string& preset : CameraPresetNames()) {
    if (preset == preset_name_or_path) return CameraPreset(preset);
  }
  if (!std::filesystem::exists(preset_name_or_path)) {
    throw Error("camera '" + preset_name_or_path + "' is neither a preset (" + KnownPresets() +
                ") nor an existing camera file");
  }
  return ReadCameraFile(preset_name_or_path);
}

Eigen::Vector3d NyuXyzFromCameraXyz(const Eigen::Vector3d& xyz) { return {xyz.x(), -xyz.y(), xyz.z()}; }
Eigen::Vector3d CameraXyzFromNyuXyz(const Eigen::Vector3d& nyu_xyz) { return {nyu_xyz.x(), -nyu_xyz.y(), nyu_xyz.z()}; }

}  // namespace handpose
