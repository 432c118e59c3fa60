#include "handpose/core/error.h"

namespace handpose {

void ThrowFileError(const std::filesystem::path& path, std::string_view what) {
  throw Error(path.string() + ": " + std::string(what));
}

void CheckInput(bool condition, std::string_view context, std::string_view what) {
  if (!condition) throw Error(std::string(context) + ": " + std::string(what));
}

}  // namespace handpose
