// A small file system of its own for one test: a tmpfs mounted on an empty folder, whose size can be
// changed and which can be made read-only, so that a test can fill the disk or take away the right to
// write while a tool runs (as root neither a full disk nor an unwritable folder can be made any other
// way). Mounting needs CAP_SYS_ADMIN: Mount() says why it could not, and the test skips.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace handpose::testing {

class SmallFilesystem {
 public:
  SmallFilesystem() = default;
  ~SmallFilesystem();  // unmounts (the files on it are gone)
  SmallFilesystem(const SmallFilesystem&) = delete;
  SmallFilesystem& operator=(const SmallFilesystem&) = delete;

  // Mounts a tmpfs of bytes (rounded up to whole pages) on folder (made if missing); "" when mounted,
  // else why not.
  std::string Mount(const std::filesystem::path& folder, std::size_t bytes);
  // The new size (the files stay); throws std::runtime_error when the kernel refuses.
  void Resize(std::size_t bytes);
  // Read-only, or writable again (the files stay).
  void SetReadOnly(bool read_only);

  const std::filesystem::path& path() const { return folder_; }

 private:
  void Remount(std::size_t bytes, bool read_only);

  std::filesystem::path folder_;
  bool mounted_ = false;
  std::size_t bytes_ = 0;
};

}  // namespace handpose::testing
