#include "handpose/model/dataset_users.h"

#include <string>

#include <nlohmann/json.hpp>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/json_error_text.h"
#include "handpose/model/hand_shape_file.h"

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
  user.shape = ParseHandShape(json, path, where);
  return user;
}

}  // namespace

std::vector<DatasetUser> ReadDatasetUsers(const std::filesystem::path& manifest_path) {
  nlohmann::json manifest;
  try {
    manifest = nlohmann::json::parse(ReadFileText(manifest_path));
  } catch (const nlohmann::json::exception& e) {
    ThrowFileError(manifest_path, std::string("is not valid JSON: ") + JsonErrorText(e));
  }
  std::vector<DatasetUser> users;
  if (!manifest.is_object() || !manifest.contains("users")) return users;
  const nlohmann::json& list = manifest["users"];
  if (!list.is_array()) ThrowFileError(manifest_path, "'users' is not an array");
  for (std::size_t i = 0; i < list.size(); ++i) {
    try {
      users.push_back(ParseUser(list[i], manifest_path, i));
    } catch (const nlohmann::json::exception& e) {
      ThrowFileError(manifest_path, "user " + std::to_string(i + 1) + " is malformed: " + JsonErrorText(e));
    }
    if (i > 0 && users[i].first_frame <= users[i - 1].last_frame) {
      ThrowFileError(manifest_path, "user " + std::to_string(i + 1) + " starts before user " + std::to_string(i) + " ends");
    }
  }
  return users;
}

}  // namespace handpose
