#include "handpose/core/error.h"

#include "handpose/core/printable_text.h"

namespace handpose {

void ThrowFileError(const std::filesystem::path& path, std::string_view what) {
  throw Error(path.string() + ": " + PrintableText(what));
}

void CheckInput(bool condition, std::string_view context, std::string_view what) {
  if (!condition) throw Error(std::string(context) + ": " + std::string(what));
}

}  // namespace handpose
