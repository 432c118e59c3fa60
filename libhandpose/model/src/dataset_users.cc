#include "handpose/model/dataset_users.h"

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"

namespace handpose {
namespace {

constexpr int kMaxFrame = 1'000'000;

DatasetUser ParseUser(const nlohmann::json& json, const std::filesystem::path& path, std::size_t index) {
  const std::string where = "user " + std::to_string(index + 1) + ": ";
  DatasetUser user;
  const long long first = json.at("first_frame").get<long long>();
  const long long last = json.at("last_frame").get<long long>();
  if (first < 1 || last < first || last > kMaxFrame) {
    ThrowFileError(path, where + "frames " + std::to_string(first) + "-" + std::to_string(last) +
                             " are not a run within 1-" + std::to_string(kMaxFrame));
  }
  user.first_frame = static_cast<int>(first);
  user.last_frame = static_cast<int>(last);
  user.scale = json.at("scale").get<double>();
  if (!std::isfinite(user.scale) || user.scale < 0.25 || user.scale > 4) ThrowFileError(path, where + "scale must lie in [0.25, 4]");
  const nlohmann::json& lengths = json.at("finger_lengths");
  if (!lengths.is_array() || lengths.size() != user.finger_lengths.factor.size()) {
    ThrowFileError(path, where + "finger_lengths must hold " + std::to_string(user.finger_lengths.factor.size()) + " factors");
  }
  for (std::size_t i = 0; i < user.finger_lengths.factor.size(); ++i) user.finger_lengths.factor[i] = lengths[i].get<double>();
  try {
    user.finger_lengths.Check();
  } catch (const Error& e) {
    ThrowFileError(path, where + e.what());
  }
  user.thickness_offset_mm = json.value("thickness_offset_mm", 0.0);
  if (!std::isfinite(user.thickness_offset_mm) || std::abs(user.thickness_offset_mm) > 50) {
    ThrowFileError(path, where + "thickness_offset_mm must lie in [-50, 50]");
  }
  return user;
}

}  // namespace

std::vector<DatasetUser> ReadDatasetUsers(const std::filesystem::path& manifest_path) {
  nlohmann::json manifest;
  try {
    manifest = nlohmann::json::parse(ReadFileText(manifest_path));
  } catch (const nlohmann::json::exception& e) {
    ThrowFileError(manifest_path, std::string("is not valid JSON: ") + e.what());
  }
  std::vector<DatasetUser> users;
  if (!manifest.is_object() || !manifest.contains("users")) return users;
  const nlohmann::json& list = manifest["users"];
  if (!list.is_array()) ThrowFileError(manifest_path, "'users' is not an array");
  for (std::size_t i = 0; i < list.size(); ++i) {
    try {
      users.push_back(ParseUser(list[i], manifest_path, i));
    } catch (const nlohmann::json::exception& e) {
      ThrowFileError(manifest_path, "user " + std::to_string(i + 1) + " is malformed: " + e.what());
    }
    if (i > 0 && users[i].first_frame <= users[i - 1].last_frame) {
      ThrowFileError(manifest_path, "user " + std::to_string(i + 1) + " starts before user " + std::to_string(i) + " ends");
    }
  }
  return users;
}

}  // namespace handpose
