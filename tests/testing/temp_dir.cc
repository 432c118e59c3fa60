#include "testing/temp_dir.h"

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <random>
#include <string>

#include "handpose/core/file_io.h"

namespace handpose::testing {

TempDir::TempDir() {
  std::random_device entropy;
  const std::filesystem::path base = std::filesystem::temp_directory_path();
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::filesystem::path candidate = base / ("handpose-test-" + std::to_string(entropy()) + std::to_string(entropy()));
    if (std::filesystem::create_directory(candidate)) {
      path_ = candidate;
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary folder under " + base.string());
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void WriteTruncatedCopy(const std::filesystem::path& source, const std::filesystem::path& target, std::size_t size) {
  const std::string bytes = ReadFileText(source);
  WriteBytes(target, bytes.substr(0, std::min(size, bytes.size())));
}

}  // namespace handpose::testing
