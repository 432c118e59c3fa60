#include "handpose/core/file_io.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>

#include "handpose/core/error.h"

namespace handpose {
namespace {

std::string ErrnoText() { return std::strerror(errno); }

template <typename Container>
Container ReadWhole(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) ThrowFileError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) ThrowFileError(path, "is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowFileError(path, "cannot open for reading: " + ErrnoText());
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) {
    // Not seekable (a pipe, /dev/stdin): read until the end.
    in.clear();
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return Container(text.begin(), text.end());
  }
  in.seekg(0, std::ios::beg);
  Container data(static_cast<std::size_t>(size), 0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(data.data()), size)) {
    ThrowFileError(path, "read failed: " + ErrnoText());
  }
  return data;
}

// A name beside the target that no other writer (thread or process) picks at the same time.
// This machine's name as it goes into temporaries' names: letters, digits and '-' only.
const std::string& HostTag() {
  static const std::string tag = [] {
    char name[256] = {};
    if (::gethostname(name, sizeof(name) - 1) != 0 || name[0] == '\0') return std::string("host");
    std::string clean;
    for (const char* c = name; *c != '\0' && clean.size() < 64; ++c) {
      const bool ok = (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || *c == '-';
      clean += ok ? *c : '-';
    }
    return clean;
  }();
  return tag;
}

// ".NAME.tmp.HOST.PID.ID": the writer's machine and process, so that a later run can tell a dead
// writer's temporary from a live one's (RemoveDeadWritersTemporaries).
std::filesystem::path TemporaryPathBeside(const std::filesystem::path& path) {
  std::random_device entropy;
  const std::uint64_t id = (std::uint64_t{entropy()} << 32) | entropy();
  return path.parent_path() / ("." + path.filename().string() + ".tmp." + HostTag() + "." + std::to_string(getpid()) +
                               "." + std::to_string(id));
}

// The file a write to path replaces: path, or the file its symbolic link names.
std::filesystem::path FollowLink(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_symlink(std::filesystem::symlink_status(path, ec))) return path;
  std::filesystem::path target = std::filesystem::weakly_canonical(path, ec);
  if (ec) ThrowFileError(path, "cannot follow the symbolic link: " + ec.message());
  return target;
}

// Whether path is a device, FIFO or socket, which a rename would replace by a regular file.
bool IsSpecialFile(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  return std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
         !std::filesystem::is_directory(status);
}

void WriteAll(int fd, const std::filesystem::path& path, const std::uint8_t* data, std::size_t size) {
  std::size_t written = 0;
  while (written < size) {
    const ssize_t n = ::write(fd, data + written, size - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string reason = ErrnoText();
      ::close(fd);
      ThrowFileError(path, "write failed: " + reason);
    }
    written += static_cast<std::size_t>(n);
  }
}

}  // namespace

std::vector<std::uint8_t> ReadFileBytes(const std::filesystem::path& path) {
  return ReadWhole<std::vector<std::uint8_t>>(path);
}

std::string ReadFileText(const std::filesystem::path& path) { return ReadWhole<std::string>(path); }

void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  WriteFileAtomically(path, {bytes});
}

void WriteFileAtomically(const std::filesystem::path& path, std::initializer_list<std::string_view> pieces) {
  WriteFileThroughTemporary(path, [&](const std::filesystem::path& temporary) {
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) ThrowFileError(path, "cannot create temporary file: " + ErrnoText());
    for (const std::string_view bytes : pieces) {
      WriteAll(fd, path, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    }
    if (::close(fd) != 0) ThrowFileError(path, "write failed: " + ErrnoText());
  });
}

void WriteFileAtomically(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

int RemoveDeadWritersTemporaries(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) return 0;
  const std::string host = "." + HostTag() + ".";
  int removed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] != '.' || !entry.is_regular_file(ec)) continue;
    // ".NAME.tmp.HOST.PID.ID", read from its end: NAME and HOST may hold dots.
    const std::size_t id_dot = name.rfind('.');
    const std::size_t pid_dot = id_dot == std::string::npos || id_dot == 0 ? std::string::npos : name.rfind('.', id_dot - 1);
    if (pid_dot == std::string::npos || pid_dot < host.size()) continue;
    const std::string pid_text = name.substr(pid_dot + 1, id_dot - pid_dot - 1);
    const std::string id_text = name.substr(id_dot + 1);
    const auto digits = [](const std::string& text) {
      return !text.empty() && text.size() <= 20 && text.find_first_not_of("0123456789") == std::string::npos;
    };
    if (!digits(pid_text) || !digits(id_text) || pid_text.size() > 9) continue;
    const std::size_t host_at = pid_dot + 1 - host.size();
    if (name.compare(host_at, host.size(), host) != 0 || host_at < 5 || name.compare(host_at - 4, 4, ".tmp") != 0) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
    if (pid <= 0 || pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;  // its writer lives
    if (std::filesystem::remove(entry.path(), ec)) ++removed;
  }
  return removed;
}

void CheckOutputFolder(const std::filesystem::path& folder, const std::filesystem::path& named) {
  std::error_code ec;
  std::filesystem::path existing = folder.empty() ? "." : folder;
  while (!std::filesystem::exists(existing, ec) && existing.has_parent_path() && existing.parent_path() != existing) {
    existing = existing.parent_path();
  }
  if (!std::filesystem::exists(existing, ec)) existing = ".";
  if (!std::filesystem::is_directory(existing, ec)) {
    ThrowFileError(named, "cannot create folder " + folder.string() + ": " + existing.string() + " is a file");
  }
  if (::access(existing.c_str(), W_OK) != 0) {
    ThrowFileError(named, (existing == folder ? "cannot write into folder " + folder.string()
                                              : "cannot create folder " + folder.string() + " in " + existing.string()) +
                              ": " + ErrnoText());
  }
}

void CheckOutputPath(const std::filesystem::path& path) {
  if (path.empty()) throw Error("cannot write a file with an empty path");
  const std::filesystem::path target = FollowLink(path);
  std::error_code ec;
  if (std::filesystem::is_directory(target, ec)) ThrowFileError(path, "is a directory, expected a file");
  if (IsSpecialFile(target)) return;
  CheckOutputFolder(target.has_parent_path() ? target.parent_path() : ".", path);
}

void MakeParentFolder(const std::filesystem::path& path) {
  const std::filesystem::path target = FollowLink(path);
  if (!target.has_parent_path() || IsSpecialFile(target)) return;
  std::error_code ec;
  std::filesystem::create_directories(target.parent_path(), ec);
  if (ec) ThrowFileError(path, "cannot create folder " + target.parent_path().string() + ": " + ec.message());
}

std::filesystem::path StagingPathFor(const std::filesystem::path& path, const std::string& suffix) {
  if (path.empty()) throw Error("cannot write a file with an empty path");
  const std::filesystem::path target = FollowLink(path);
  if (IsSpecialFile(target)) {
    std::error_code ec;
    return TemporaryPathBeside(std::filesystem::temp_directory_path(ec) / (target.filename().string() + suffix));
  }
  return target.string() + suffix;
}

void MoveFileOver(const std::filesystem::path& written, const std::filesystem::path& path) {
  const std::filesystem::path target = FollowLink(path);
  std::error_code ec;
  if (std::filesystem::is_directory(target, ec)) ThrowFileError(path, "is a directory, expected a file");
  if (IsSpecialFile(target)) {
    const std::vector<std::uint8_t> bytes = ReadFileBytes(written);
    const int out = ::open(target.c_str(), O_WRONLY | O_CLOEXEC);
    if (out < 0) ThrowFileError(path, "cannot open for writing: " + ErrnoText());
    WriteAll(out, path, bytes.data(), bytes.size());
    if (::close(out) != 0) ThrowFileError(path, "write failed: " + ErrnoText());
    std::filesystem::remove(written, ec);
    return;
  }
  if (::rename(written.c_str(), target.c_str()) != 0) ThrowFileError(path, "cannot replace file: " + ErrnoText());
}

void WriteFileThroughTemporary(const std::filesystem::path& path,
                               const std::function<void(const std::filesystem::path& temporary)>& write) {
  CheckOutputPath(path);
  MakeParentFolder(path);
  std::error_code ec;
  const std::filesystem::path target = FollowLink(path);
  const std::filesystem::path temp =
      IsSpecialFile(target) ? StagingPathFor(target, "")
                            : TemporaryPathBeside(target.has_parent_path() ? target : "./" / target);
  try {
    write(temp);
    const int fd = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) ThrowFileError(path, "the temporary file was not written");
    const bool synced = ::fsync(fd) == 0;
    ::close(fd);
    if (!synced) ThrowFileError(path, "flush failed: " + ErrnoText());
    MoveFileOver(temp, path);
  } catch (...) {
    std::filesystem::remove(temp, ec);
    throw;
  }
}

}  // namespace handpose
