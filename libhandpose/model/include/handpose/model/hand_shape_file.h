// Hand shape files (docs/formats.md "Hand shape file"): one JSON object with a user's "scale",
// "finger_lengths" (5 factors: little, ring, middle, index, thumb) and "thickness_offset_mm" (may be
// left out: 0), the fields synth's manifest.json gives each of its users. fit-dataset --shape reads
// one, and writes each sequence's estimated shape as one (fit/shape_<first frame>.json).
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "handpose/model/hand_shape.h"

namespace handpose {

// Throws Error naming the file for JSON that does not parse, a missing field or a value outside
// HandShape's bounds.
HandShape ReadHandShapeFile(const std::filesystem::path& path);
void WriteHandShapeFile(const std::filesystem::path& path, const HandShape& shape);

// The shape fields of a JSON object (a shape file's, or a manifest user's); where (e.g. "user 2: ")
// starts each message. Throws Error naming path.
HandShape ParseHandShape(const nlohmann::json& json, const std::filesystem::path& path, const std::string& where = "");
nlohmann::json HandShapeToJson(const HandShape& shape);

}  // namespace handpose
