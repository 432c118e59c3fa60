#include "handpose/core/json_error_text.h"

namespace handpose {

std::string JsonErrorText(const std::exception& error) {
  const std::string text = error.what();
  if (text.rfind("[json.exception.", 0) == 0) {
    const std::size_t end = text.find("] ");
    if (end != std::string::npos) return text.substr(end + 2);
  }
  return text;
}

}  // namespace handpose
