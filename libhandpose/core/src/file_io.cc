#include "handpose/core/file_io.h"

#include <fcntl.h>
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
std::filesystem::path TemporaryPathBeside(const std::filesystem::path& path) {
  std::random_device entropy;
  const std::uint64_t id = (std::uint64_t{entropy()} << 32) | entropy();
  return path.parent_path() /
         ("." + path.filename().string() + ".tmp." + std::to_string(getpid()) + "." + std::to_string(id));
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
      std::size_t written = 0;
      while (written < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
          const std::string reason = ErrnoText();
          ::close(fd);
          ThrowFileError(path, "write failed: " + reason);
        }
        written += static_cast<std::size_t>(n);
      }
    }
    if (::close(fd) != 0) ThrowFileError(path, "write failed: " + ErrnoText());
  });
}

void WriteFileAtomically(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

void WriteFileThroughTemporary(const std::filesystem::path& path,
                               const std::function<void(const std::filesystem::path& temporary)>& write) {
  if (path.empty()) throw Error("cannot write a file with an empty path");
  std::error_code ec;
  const std::filesystem::path parent = path.has_parent_path() ? path.parent_path() : ".";
  std::filesystem::create_directories(parent, ec);
  if (ec) ThrowFileError(path, "cannot create folder " + parent.string() + ": " + ec.message());
  const std::filesystem::path temp = TemporaryPathBeside(path.has_parent_path() ? path : "./" / path);
  try {
    write(temp);
    const int fd = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) ThrowFileError(path, "the temporary file was not written");
    const bool synced = ::fsync(fd) == 0;
    ::close(fd);
    if (!synced) ThrowFileError(path, "flush failed: " + ErrnoText());
    if (::rename(temp.c_str(), path.c_str()) != 0) ThrowFileError(path, "cannot replace file: " + ErrnoText());
  } catch (...) {
    std::filesystem::remove(temp, ec);
    throw;
  }
}

}  // namespace handpose
