// A fresh folder for one test's files, removed with everything in it when the object goes away.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace handpose::testing {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::filesystem::path& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Writes bytes to a file (non-atomically: tests use it to make damaged inputs).
void WriteBytes(const std::filesystem::path& path, const std::string& bytes);
// The first `size` bytes of a file, written to another (a truncated copy).
void WriteTruncatedCopy(const std::filesystem::path& source, const std::filesystem::path& target, std::size_t size);

}  // namespace handpose::testing
