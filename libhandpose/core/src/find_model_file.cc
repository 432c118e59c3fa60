#include "handpose/core/find_model_file.h"

#include <cstdlib>
#include <system_error>

#include "handpose/core/error.h"

namespace handpose {
namespace {

bool IsFile(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

const char* ModelDirVariable() {
  const char* dir = std::getenv("HANDPOSE_MODEL_DIR");
  return dir != nullptr && *dir != '\0' ? dir : nullptr;
}

}  // namespace

std::vector<std::filesystem::path> ModelSearchFolders() {
  std::vector<std::filesystem::path> folders;
  if (const char* dir = ModelDirVariable()) folders.emplace_back(dir);
  folders.emplace_back(HANDPOSE_INSTALLED_MODEL_DIR);
  folders.emplace_back(HANDPOSE_SOURCE_MODEL_DIR);
  return folders;
}

std::filesystem::path FindModelFile(std::string_view name, std::string_view what, const std::string& explicit_path) {
  if (!explicit_path.empty()) {
    if (!IsFile(explicit_path)) throw Error("no " + std::string(what) + " file: " + explicit_path + " does not exist");
    return explicit_path;
  }
  if (const char* dir = ModelDirVariable()) {
    const std::filesystem::path path = std::filesystem::path(dir) / name;
    if (!IsFile(path)) {
      throw Error("no " + std::string(what) + " model: HANDPOSE_MODEL_DIR=" + dir + " holds no " + std::string(name));
    }
    return path;
  }
  std::string searched;
  const std::vector<std::filesystem::path> folders = ModelSearchFolders();
  for (std::size_t i = 0; i < folders.size(); ++i) {
    const std::filesystem::path path = folders[i] / name;
    if (IsFile(path)) return path;
    searched += (i == 0 ? "" : i + 1 == folders.size() ? " or " : ", ") + folders[i].string();
  }
  throw Error("no " + std::string(what) + " model " + std::string(name) + " in " + searched +
              " (give its path or set HANDPOSE_MODEL_DIR)");
}

}  // namespace handpose
