#include "handpose/core/camera_file.h"

#include <algorithm>
#include <cctype>
#include <climits>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/json_error_text.h"

namespace handpose {
namespace {

double NumberField(const nlohmann::json& json, const char* field, const std::string& context) {
  if (!json.contains(field)) throw Error(context + ": missing field '" + field + "'");
  if (!json[field].is_number()) throw Error(context + ": field '" + field + "' must be a number");
  return json[field].get<double>();
}

int IntegerField(const nlohmann::json& json, const char* field, const std::string& context) {
  if (!json.contains(field)) throw Error(context + ": missing field '" + field + "'");
  if (!json[field].is_number_integer() || json[field].get<long long>() < INT_MIN || json[field].get<long long>() > INT_MAX) {
    throw Error(context + ": field '" + field + "' must be an integer");
  }
  return json[field].get<int>();
}

std::vector<double> NumberArray(const nlohmann::json& json, const char* field, std::size_t size,
                                const std::string& context) {
  if (!json.contains(field) || !json[field].is_array() || json[field].size() != size) {
    throw Error(context + ": field '" + field + "' must be an array of " + std::to_string(size) + " numbers");
  }
  std::vector<double> values;
  for (const auto& value : json[field]) {
    if (!value.is_number()) throw Error(context + ": field '" + field + "' must hold numbers only");
    values.push_back(value.get<double>());
  }
  return values;
}

nlohmann::json ParseJsonFile(const std::filesystem::path& path) {
  try {
    return nlohmann::json::parse(ReadFileText(path));
  } catch (const nlohmann::json::exception& e) {
    ThrowFileError(path, std::string("not valid JSON: ") + JsonErrorText(e));
  }
}

}  // namespace

nlohmann::json CameraToJson(const Camera& camera) {
  const CameraIntrinsics& k = camera.intrinsics;
  nlohmann::json json = {{"name", camera.name}, {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy},
                         {"width", k.width}, {"height", k.height}, {"depth_unit_mm", k.depth_unit_mm}};
  std::vector<double> rotation;
  const Eigen::Matrix3d r = camera.camera_to_reference.linear();
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) rotation.push_back(r(row, col));
  }
  const Eigen::Vector3d t = camera.camera_to_reference.translation();
  json["camera_to_reference"] = {{"rotation", rotation}, {"translation_mm", {t.x(), t.y(), t.z()}}};
  return json;
}

Camera CameraFromJson(const nlohmann::json& json, const std::string& context) {
  if (!json.is_object()) throw Error(context + ": a camera must be a JSON object");
  Camera camera;
  camera.name = "camera";
  if (json.contains("name")) {
    const auto allowed = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'; };
    const std::string name = json["name"].is_string() ? json["name"].get<std::string>() : std::string();
    if (name.empty() || name.size() > 64 || !std::all_of(name.begin(), name.end(), allowed)) {
      throw Error(context + ": 'name' must be 1-64 letters, digits, '_', '-' or '.'");
    }
    camera.name = name;
  }
  CameraIntrinsics& k = camera.intrinsics;
  k.fx = NumberField(json, "fx", context);
  k.fy = NumberField(json, "fy", context);
  k.cx = NumberField(json, "cx", context);
  k.cy = NumberField(json, "cy", context);
  k.width = IntegerField(json, "width", context);
  k.height = IntegerField(json, "height", context);
  k.depth_unit_mm = json.contains("depth_unit_mm") ? NumberField(json, "depth_unit_mm", context) : 1.0;
  if (json.contains("camera_to_reference")) {
    const nlohmann::json& pose = json["camera_to_reference"];
    const std::string pose_context = context + ": camera_to_reference";
    const std::vector<double> r = NumberArray(pose, "rotation", 9, pose_context);
    const std::vector<double> t = NumberArray(pose, "translation_mm", 3, pose_context);
    Eigen::Matrix3d rotation;
    for (int i = 0; i < 9; ++i) rotation(i / 3, i % 3) = r[static_cast<std::size_t>(i)];
    camera.camera_to_reference.linear() = rotation;
    camera.camera_to_reference.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  }
  try {
    camera.Check();
  } catch (const Error& e) {
    throw Error(context + ": " + e.what());
  }
  return camera;
}

std::vector<Camera> ReadCameraRigFile(const std::filesystem::path& path) {
  const nlohmann::json json = ParseJsonFile(path);
  if (!json.contains("cameras")) return {CameraFromJson(json, path.string())};
  if (!json["cameras"].is_array() || json["cameras"].empty()) {
    ThrowFileError(path, "'cameras' must be a non-empty array");
  }
  std::vector<Camera> cameras;
  for (std::size_t i = 0; i < json["cameras"].size(); ++i) {
    cameras.push_back(CameraFromJson(json["cameras"][i], path.string() + ": cameras[" + std::to_string(i) + "]"));
  }
  return cameras;
}

Camera ReadCameraFile(const std::filesystem::path& path) { return ReadCameraRigFile(path).front(); }

void WriteCameraFile(const std::filesystem::path& path, const Camera& camera) {
  WriteFileAtomically(path, CameraToJson(camera).dump(2) + "\n");
}

void WriteCameraRigFile(const std::filesystem::path& path, const std::vector<Camera>& cameras) {
  nlohmann::json json;
  json["cameras"] = nlohmann::json::array();
  for (const Camera& camera : cameras) json["cameras"].push_back(CameraToJson(camera));
  WriteFileAtomically(path, json.dump(2) + "\n");
}

}  // namespace handpose
