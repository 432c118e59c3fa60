#include "testing/test_data.h"

#include <cstdlib>

namespace handpose::testing {

std::filesystem::path SharedDataDir() {
  if (const char* dir = std::getenv("HANDPOSE_SHARED_DATA_DIR"); dir != nullptr && *dir != '\0') return dir;
  return HANDPOSE_SHARED_DATA_DIR;
}

std::optional<std::filesystem::path> SharedDataFile(const std::string& relative_path) {
  const std::filesystem::path path = SharedDataDir() / relative_path;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  return path;
}

std::string MissingSharedData(const std::string& relative_path) {
  return "skipped: reference file " + (SharedDataDir() / relative_path).string() +
         " is absent (../shared/data is not beside the project)";
}

std::filesystem::path SourceDir() { return HANDPOSE_SOURCE_DIR; }
std::filesystem::path BinaryDir() { return HANDPOSE_BINARY_DIR; }

}  // namespace handpose::testing
