#include "testing/small_filesystem.h"

#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace handpose::testing {

SmallFilesystem::~SmallFilesystem() {
  if (mounted_) ::umount2(folder_.c_str(), MNT_DETACH);
}

std::string SmallFilesystem::Mount(const std::filesystem::path& folder, std::size_t bytes) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  const std::string options = "size=" + std::to_string(bytes) + ",mode=0755";
  if (::mount("tmpfs", folder.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, options.c_str()) != 0) {
    return "cannot mount a tmpfs on " + folder.string() + ": " + std::strerror(errno) + " (it needs root or CAP_SYS_ADMIN)";
  }
  folder_ = folder;
  mounted_ = true;
  bytes_ = bytes;
  return "";
}

void SmallFilesystem::Remount(std::size_t bytes, bool read_only) {
  const std::string options = "size=" + std::to_string(bytes);
  const unsigned long flags = MS_REMOUNT | MS_NOSUID | MS_NODEV | (read_only ? MS_RDONLY : 0);
  if (!mounted_ || ::mount("tmpfs", folder_.c_str(), "tmpfs", flags, options.c_str()) != 0) {
    throw std::runtime_error("cannot remount " + folder_.string() + ": " + std::strerror(errno));
  }
  bytes_ = bytes;
}

void SmallFilesystem::Resize(std::size_t bytes) { Remount(bytes, false); }

void SmallFilesystem::SetReadOnly(bool read_only) { Remount(bytes_, read_only); }

}  // namespace handpose::testing
