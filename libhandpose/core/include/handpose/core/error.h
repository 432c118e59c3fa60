// handpose reports every failure as a handpose::Error: an exception whose message says what was wrong
// and where (a file, a frame, a field), so that a tool can print it as one line and exit non-zero. The
// library never prints and never exits.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace handpose {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// "path: what", the form of every error about a file; what is made printable (printable_text.h), since
// it may quote the file's bytes.
[[noreturn]] void ThrowFileError(const std::filesystem::path& path, std::string_view what);

// Throws Error(context + ": " + what) unless condition holds. For checks of input, not of invariants.
void CheckInput(bool condition, std::string_view context, std::string_view what);

}  // namespace handpose
