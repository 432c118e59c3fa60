// Camera files: JSON describing one camera or a rig of several (docs/formats.md, "Camera file").
//   {"name": "nyu", "fx": 588.03, "fy": 587.07, "cx": 320, "cy": 240, "width": 640, "height": 480,
//    "depth_unit_mm": 1.0,
//    "camera_to_reference": {"rotation": [r00, r01, ..., r22], "translation_mm": [tx, ty, tz]}}
// camera_to_reference is optional (identity). A rig file is {"cameras": [camera, camera, ...]}.
#pragma once

#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "handpose/core/camera.h"

namespace handpose {

nlohmann::json CameraToJson(const Camera& camera);
// Parses one camera; errors name context and the offending field.
Camera CameraFromJson(const nlohmann::json& json, const std::string& context);

// Reads a file holding one camera (or the first camera of a rig).
Camera ReadCameraFile(const std::filesystem::path& path);
std::vector<Camera> ReadCameraRigFile(const std::filesystem::path& path);
void WriteCameraFile(const std::filesystem::path& path, const Camera& camera);
void WriteCameraRigFile(const std::filesystem::path& path, const std::vector<Camera>& cameras);

}  // namespace handpose
