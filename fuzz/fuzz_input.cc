#include "fuzz/fuzz_input.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>

#include "handpose/core/error.h"

namespace handpose::fuzz {

InputFile::InputFile(const std::string& file_name) {
  std::error_code ec;
  const std::filesystem::path root = std::filesystem::is_directory("/dev/shm", ec) ? std::filesystem::path("/dev/shm")
                                                                                     : std::filesystem::temp_directory_path();
  folder_ = root / ("handpose-fuzz-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder_);
  path_ = folder_ / file_name;
}

InputFile::~InputFile() {
  std::error_code ec;
  std::filesystem::remove_all(folder_, ec);
}

void InputFile::Write(const std::uint8_t* data, std::size_t size) const {
  std::ofstream out(path_, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path_.c_str());
    std::abort();
  }
}

void ExpectReadOrFileError(const std::filesystem::path& path, const std::function<void()>& read) {
  static const bool verbose = std::getenv("HANDPOSE_FUZZ_VERBOSE") != nullptr;
  try {
    read();
    if (verbose) std::fprintf(stderr, "fuzz: read\n");
  } catch (const Error& e) {
    const std::string message = e.what();
    if (verbose) std::fprintf(stderr, "fuzz: %s\n", message.c_str());
    const bool one_line = message.find('\n') == std::string::npos && !message.empty();
    const bool names_file = message.find(path.filename().string()) != std::string::npos;
    if (!one_line || !names_file) {
      std::fprintf(stderr, "fuzz: the error on %s is not one line naming the file:\n%s\n", path.c_str(), message.c_str());
      std::abort();
    }
  }
}

}  // namespace handpose::fuzz
