// What every harness of fuzz/ shares. handpose's readers take a path, so a harness writes libFuzzer's
// bytes to a file of its own (InputFile, under /dev/shm when it exists: a write to memory, not to disk)
// and reads it back with ExpectReadOrFileError, which holds the reader to the project's contract for a
// malformed file: either it is read, or the reader throws handpose::Error with one line that names the
// file. Any other exception escapes, and libFuzzer reports it as a crash, as it does a sanitizer
// report, an allocation over -malloc_limit_mb and an input slower than -timeout.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

namespace handpose::fuzz {

class InputFile {
 public:
  // file_name: the file's name, whose extension some readers go by (".png", ".dae").
  explicit InputFile(const std::string& file_name);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  // Replaces the file's bytes.
  void Write(const std::uint8_t* data, std::size_t size) const;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path folder_;
  std::filesystem::path path_;
};

// Runs read; a handpose::Error it throws must be one line naming path, else the process aborts with
// the message. With HANDPOSE_FUZZ_VERBOSE set, prints each outcome (for looking at a corpus).
void ExpectReadOrFileError(const std::filesystem::path& path, const std::function<void()>& read);

}  // namespace handpose::fuzz
