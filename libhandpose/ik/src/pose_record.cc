#include "handpose/ik/pose_record.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/json_error_text.h"
#include "handpose/core/plausible_coordinate.h"

namespace handpose {
namespace {

class LineError {
 public:
  LineError(const std::filesystem::path& path, int line) : path_(path), line_(line) {}
  [[noreturn]] void operator()(const std::string& what) const {
    ThrowFileError(path_, "line " + std::to_string(line_) + ": " + what);
  }

 private:
  const std::filesystem::path& path_;
  int line_;
};

double Number(const nlohmann::ordered_json& json, const std::string& field, const LineError& fail) {
  if (!json.is_number()) fail("'" + field + "' must be a number");
  const double value = json.get<double>();
  if (!std::isfinite(value)) fail("'" + field + "' is not finite");
  return value;
}

const nlohmann::ordered_json& Field(const nlohmann::ordered_json& object, const std::string& field, const LineError& fail) {
  const auto it = object.find(field);
  if (it == object.end()) fail("missing field '" + field + "'");
  return *it;
}

template <typename Vector>
void NumberArray(const nlohmann::ordered_json& json, const std::string& field, Vector& out, const LineError& fail) {
  if (!json.is_array() || json.size() != static_cast<std::size_t>(out.size())) {
    fail("'" + field + "' must be an array of " + std::to_string(out.size()) + " numbers");
  }
  for (Eigen::Index i = 0; i < out.size(); ++i) {
    out[i] = Number(json[static_cast<std::size_t>(i)], field, fail);
    if (!IsPlausibleCoordinate(out[i])) fail("'" + field + "' holds " + std::to_string(out[i]) + ", beyond any pose's (1e6)");
  }
}

nlohmann::ordered_json Array(const Eigen::Ref<const Eigen::VectorXd>& values) {
  nlohmann::ordered_json array = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < values.size(); ++i) array.push_back(values[i]);
  return array;
}

void CheckFinite(double value, const std::string& what) {
  CheckInput(std::isfinite(value), "PoseRecord", what + " is not finite");
}

}  // namespace

PoseRecord MissingPoseRecord(int frame, const std::string& note) {
  PoseRecord record;
  record.frame = frame;
  record.has_pose = false;
  record.note = note;
  return record;
}

std::string PoseRecordToJsonLine(const PoseRecord& record) {
  if (!record.has_pose) {
    return nlohmann::ordered_json{{"frame", record.frame}, {"has_pose", false}, {"note", record.note}}.dump();
  }
  CheckInput(static_cast<int>(record.keypoints.size()) == kPoseRecordKeypointCount, "PoseRecord",
             "frame " + std::to_string(record.frame) + " holds " + std::to_string(record.keypoints.size()) +
                 " keypoints, expected 14");
  const std::string frame = "frame " + std::to_string(record.frame);
  CheckPoseCoefficients(record.coefficients, "PoseRecord " + frame);
  CheckFinite(record.scale, frame + " scale");
  CheckInput(std::isfinite(record.thickness_mm) && std::abs(record.thickness_mm) < 10, "PoseRecord",
             frame + " thickness_offset_mm must lie in (-10, 10)");
  CheckFinite(record.objective, frame + " objective");
  CheckFinite(record.residual_px, frame + " residual_px");
  nlohmann::ordered_json keypoints = nlohmann::ordered_json::array();
  for (const PoseRecordKeypoint& keypoint : record.keypoints) {
    CheckInput(keypoint.uvd.allFinite() && keypoint.xyz.allFinite() && std::isfinite(keypoint.confidence),
               "PoseRecord", frame + " keypoint " + keypoint.name + " is not finite");
    keypoints.push_back({{"name", keypoint.name}, {"uvd", Array(keypoint.uvd)}, {"xyz", Array(keypoint.xyz)},
                         {"confidence", keypoint.confidence}});
  }
  nlohmann::ordered_json timings = nlohmann::ordered_json::object();
  for (const auto& [stage, ms] : record.timings_ms) timings[stage] = ms;
  nlohmann::ordered_json json = {{"frame", record.frame},
                                 {"hand", record.hand},
                                 {"side", HandSideName(record.side)},
                                 {"coefficients", Array(record.coefficients)},
                                 {"scale", record.scale}};
  if (record.thickness_mm != 0) json["thickness_offset_mm"] = record.thickness_mm;
  json["keypoints"] = keypoints;
  json["objective"] = record.objective;
  json["residual_px"] = record.residual_px;
  json["residual_mm"] = nullptr;
  json["timings_ms"] = timings;
  if (std::isfinite(record.residual_mm)) json["residual_mm"] = record.residual_mm;
  return json.dump();
}

PoseRecord ParsePoseRecordLine(const std::string& line, const std::filesystem::path& path, int line_number) {
  const LineError fail(path, line_number);
  nlohmann::ordered_json json;
  try {
    json = nlohmann::ordered_json::parse(line);
  } catch (const nlohmann::ordered_json::parse_error&) {
    fail("not a complete JSON object (truncated?)");
  } catch (const nlohmann::ordered_json::exception& e) {
    fail(std::string("not valid JSON: ") + JsonErrorText(e));  // e.g. a number beyond double's range
  }
  if (!json.is_object()) fail("not a JSON object");
  PoseRecord record;
  const nlohmann::ordered_json& frame = Field(json, "frame", fail);
  if (!frame.is_number_integer() || frame.get<long long>() < 1 || frame.get<long long>() > kMaxPoseRecordFrame) {
    fail("'frame' must be an integer from 1 to " + std::to_string(kMaxPoseRecordFrame));
  }
  record.frame = frame.get<int>();
  if (const auto has_pose = json.find("has_pose"); has_pose != json.end()) {
    if (!has_pose->is_boolean()) fail("'has_pose' must be true or false");
    if (!has_pose->get<bool>()) {
      record.has_pose = false;
      const auto note = json.find("note");
      if (note != json.end() && note->is_string()) record.note = note->get<std::string>();
      return record;
    }
  }
  if (const auto hand = json.find("hand"); hand != json.end()) {
    if (!hand->is_number_integer() || hand->get<long long>() < 1 || hand->get<long long>() > 1'000'000) {
      fail("'hand' must be an integer from 1 to 1000000");
    }
    record.hand = hand->get<int>();
  }
  if (const auto side = json.find("side"); side != json.end()) {
    if (!side->is_string() || (*side != "right" && *side != "left")) fail("'side' must be \"right\" or \"left\"");
    record.side = *side == "left" ? HandSide::kLeft : HandSide::kRight;
  }
  NumberArray(Field(json, "coefficients", fail), "coefficients", record.coefficients, fail);
  record.scale = Number(Field(json, "scale", fail), "scale", fail);
  if (record.scale <= 0 || record.scale > 100) fail("'scale' must be positive and at most 100");
  if (const auto thickness = json.find("thickness_offset_mm"); thickness != json.end()) {
    record.thickness_mm = Number(*thickness, "thickness_offset_mm", fail);
    if (!(std::abs(record.thickness_mm) < 10)) fail("'thickness_offset_mm' must lie in (-10, 10)");
  }
  const nlohmann::ordered_json& keypoints = Field(json, "keypoints", fail);
  if (!keypoints.is_array() || keypoints.size() != static_cast<std::size_t>(kPoseRecordKeypointCount)) {
    fail("'keypoints' must hold 14 keypoints");
  }
  for (const nlohmann::ordered_json& entry : keypoints) {
    if (!entry.is_object()) fail("a keypoint must be an object");
    PoseRecordKeypoint keypoint;
    const nlohmann::ordered_json& name = Field(entry, "name", fail);
    if (!name.is_string()) fail("a keypoint's 'name' must be a string");
    keypoint.name = name.get<std::string>();
    NumberArray(Field(entry, "uvd", fail), "uvd", keypoint.uvd, fail);
    NumberArray(Field(entry, "xyz", fail), "xyz", keypoint.xyz, fail);
    keypoint.confidence = Number(Field(entry, "confidence", fail), "confidence", fail);
    record.keypoints.push_back(keypoint);
  }
  record.objective = Number(Field(json, "objective", fail), "objective", fail);
  record.residual_px = Number(Field(json, "residual_px", fail), "residual_px", fail);
  const nlohmann::ordered_json& residual_mm = Field(json, "residual_mm", fail);
  if (!residual_mm.is_null()) record.residual_mm = Number(residual_mm, "residual_mm", fail);
  const nlohmann::ordered_json& timings = Field(json, "timings_ms", fail);
  if (!timings.is_object()) fail("'timings_ms' must be an object");
  for (const auto& [stage, ms] : timings.items()) record.timings_ms.emplace_back(stage, Number(ms, "timings_ms." + stage, fail));
  return record;
}

void WritePoseRecords(const std::filesystem::path& path, const std::vector<PoseRecord>& records) {
  std::string text;
  for (const PoseRecord& record : records) {
    try {
      text += PoseRecordToJsonLine(record);
    } catch (const Error& e) {
      ThrowFileError(path, e.what());
    }
    text += '\n';
  }
  WriteFileAtomically(path, text);
}

std::vector<PoseRecord> ReadPoseRecords(const std::filesystem::path& path) {
  const std::string text = ReadFileText(path);
  std::vector<PoseRecord> records;
  std::istringstream stream(text);
  std::string line;
  int number = 0;
  while (std::getline(stream, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    PoseRecord record = ParsePoseRecordLine(line, path, number);
    if (!records.empty()) {
      // Frames in order; a frame's hands, each with a pose, in increasing id.
      const PoseRecord& last = records.back();
      const bool next_hand = record.frame == last.frame && record.has_pose && last.has_pose && record.hand > last.hand;
      if (record.frame < last.frame || (record.frame == last.frame && !next_hand)) {
        ThrowFileError(path, "line " + std::to_string(number) + ": frame " + std::to_string(record.frame) +
                                 (record.frame == last.frame ? ", hand " + std::to_string(record.hand) +
                                                                   " does not follow hand " + std::to_string(last.hand)
                                                             : " does not follow frame " + std::to_string(last.frame)));
      }
    }
    records.push_back(std::move(record));
  }
  if (records.empty()) ThrowFileError(path, "holds no pose records");
  return records;
}

JointFrame PoseRecordUvd(const PoseRecord& record) {
  JointFrame frame = JointFrame::Constant(kPoseRecordKeypointCount, 3, std::numeric_limits<double>::quiet_NaN());
  if (!record.has_pose) return frame;
  CheckInput(static_cast<int>(record.keypoints.size()) == kPoseRecordKeypointCount, "PoseRecord",
             "frame " + std::to_string(record.frame) + " holds " + std::to_string(record.keypoints.size()) +
                 " keypoints, expected 14");
  for (std::size_t k = 0; k < record.keypoints.size(); ++k) {
    frame.row(static_cast<Eigen::Index>(k)) = record.keypoints[k].uvd.transpose();
  }
  return frame;
}

JointFrames PoseRecordsUvd(const std::vector<PoseRecord>& records, int frames) {
  int last = frames;
  for (const PoseRecord& record : records) last = std::max(last, record.frame);
  const PoseRecord missing = MissingPoseRecord(1, "");
  JointFrames uvd(static_cast<std::size_t>(last), PoseRecordUvd(missing));
  for (std::size_t i = 0; i < records.size(); ++i) {
    const PoseRecord& record = records[i];
    CheckInput(i == 0 || records[i - 1].frame != record.frame, "PoseRecordsUvd",
               "frame " + std::to_string(record.frame) + " has several hands; choose one (its id or its side)");
    uvd[static_cast<std::size_t>(record.frame - 1)] = PoseRecordUvd(record);
  }
  return uvd;
}

std::vector<PoseRecord> SelectPoseRecords(const std::vector<PoseRecord>& records, std::optional<int> hand,
                                          std::optional<HandSide> side) {
  std::vector<PoseRecord> kept;
  for (const PoseRecord& record : records) {
    const bool chosen = !record.has_pose || ((!hand || record.hand == *hand) && (!side || record.side == *side));
    const bool frame_seen = !kept.empty() && kept.back().frame == record.frame;
    if (chosen && record.has_pose && frame_seen && !kept.back().has_pose) kept.pop_back();  // a left-out hand's stand-in
    if (chosen && (record.has_pose || !frame_seen)) {
      kept.push_back(record);
    } else if (!chosen && !frame_seen) {
      kept.push_back(MissingPoseRecord(record.frame, "no hand of the chosen id or side"));
    }
  }
  return kept;
}

}  // namespace handpose
