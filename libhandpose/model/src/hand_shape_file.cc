#include "handpose/model/hand_shape_file.h"

#include <cmath>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/json_error_text.h"

namespace handpose {

HandShape ParseHandShape(const nlohmann::json& json, const std::filesystem::path& path, const std::string& where) {
  if (!json.is_object()) ThrowFileError(path, where + "a hand shape must be a JSON object");
  HandShape shape;
  try {
    shape.scale = json.at("scale").get<double>();
    const nlohmann::json& lengths = json.at("finger_lengths");
    if (!lengths.is_array() || lengths.size() != shape.finger_lengths.factor.size()) {
      ThrowFileError(path, where + "finger_lengths must hold " + std::to_string(shape.finger_lengths.factor.size()) + " factors");
    }
    for (std::size_t i = 0; i < shape.finger_lengths.factor.size(); ++i) shape.finger_lengths.factor[i] = lengths[i].get<double>();
    shape.thickness_offset_mm = json.value("thickness_offset_mm", 0.0);
  } catch (const nlohmann::json::exception& e) {
    ThrowFileError(path, where + "is not a hand shape: " + JsonErrorText(e));
  }
  if (!std::isfinite(shape.scale) || shape.scale < 0.25 || shape.scale > 4) ThrowFileError(path, where + "scale must lie in [0.25, 4]");
  for (double factor : shape.finger_lengths.factor) {
    if (!std::isfinite(factor) || factor < 0.5 || factor > 2) ThrowFileError(path, where + "finger_lengths must lie in [0.5, 2]");
  }
  if (!std::isfinite(shape.thickness_offset_mm) || std::abs(shape.thickness_offset_mm) >= 10) {
    ThrowFileError(path, where + "thickness_offset_mm must lie in (-10, 10)");
  }
  return shape;
}

nlohmann::json HandShapeToJson(const HandShape& shape) {
  return {{"scale", shape.scale},
          {"finger_lengths", shape.finger_lengths.factor},
          {"thickness_offset_mm", shape.thickness_offset_mm}};
}

HandShape ReadHandShapeFile(const std::filesystem::path& path) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(ReadFileText(path));
  } catch (const nlohmann::json::exception& e) {
    ThrowFileError(path, std::string("is not valid JSON: ") + JsonErrorText(e));
  }
  return ParseHandShape(json, path);
}

void WriteHandShapeFile(const std::filesystem::path& path, const HandShape& shape) {
  shape.Check();
  WriteFileAtomically(path, HandShapeToJson(shape).dump(1) + "\n");
}

}  // namespace handpose
