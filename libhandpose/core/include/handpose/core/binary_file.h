// Versioned binary files: the container of every model handpose trains (forest, ConvNet, ...).
//
// A file starts with two readable lines, so `head -2 model.bin` says what it is:
//   handpose <kind> <version>
//   {"one-line": "JSON metadata"}
// then the payload: its size (uint64), the bytes, and their CRC-32 (uint32), all little-endian. A
// reader names the file and what is wrong when the kind or version does not match, the file is
// truncated, or the checksum fails. Writes are atomic (file_io.h).
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include <nlohmann/json.hpp>

namespace handpose {

// Serialises plain values into a growing byte buffer, little-endian (the only byte order handpose
// runs on; a static_assert in the source checks it).
class BinaryWriter {
 public:
  template <typename T>
  void Write(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    Append(&value, sizeof(T));
  }
  template <typename T>
  void WriteArray(std::span<const T> values) {
    static_assert(std::is_trivially_copyable_v<T>);
    Write<std::uint64_t>(values.size());
    Append(values.data(), values.size_bytes());
  }
  void WriteString(std::string_view text);
  // Room for this many bytes in all, so a large payload grows without being copied.
  void Reserve(std::size_t size) { bytes_.reserve(size); }

  const std::string& bytes() const { return bytes_; }
  // The bytes, moved out (the writer is left empty).
  std::string TakeBytes() { return std::move(bytes_); }

 private:
  void Append(const void* data, std::size_t size);
  std::string bytes_;
};

// Reads what BinaryWriter wrote, checking every read against the end of the data. Errors name the
// source (usually the file) and the field being read.
class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, std::string source);

  template <typename T>
  T Read(std::string_view field) {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    Take(&value, sizeof(T), field);
    return value;
  }
  // Reads an array written by WriteArray; its stored length must equal values.size().
  template <typename T>
  void ReadArray(std::string_view field, std::span<T> values) {
    static_assert(std::is_trivially_copyable_v<T>);
    CheckLength(field, Read<std::uint64_t>(field), values.size());
    Take(values.data(), values.size_bytes(), field);
  }
  // Reads an array written by WriteArray whose length is not known in advance (at most max_length).
  template <typename Vector>
  Vector ReadVector(std::string_view field, std::uint64_t max_length) {
    const std::uint64_t length = Read<std::uint64_t>(field);
    CheckMaxLength(field, length, max_length);
    Vector values(length);
    Take(values.data(), length * sizeof(typename Vector::value_type), field);
    return values;
  }
  std::string ReadString(std::string_view field);
  // The next size bytes, as a view into the data this reader was made from.
  std::string_view ReadBytes(std::size_t size, std::string_view field);

  // Throws unless every byte has been read (a file longer than its content is damaged too).
  void ExpectEnd() const;
  std::size_t remaining() const { return bytes_.size() - offset_; }

 private:
  void Take(void* out, std::size_t size, std::string_view field);
  void CheckLength(std::string_view field, std::uint64_t stored, std::uint64_t expected) const;
  void CheckMaxLength(std::string_view field, std::uint64_t stored, std::uint64_t max_length) const;

  std::string_view bytes_;
  std::size_t offset_ = 0;
  std::string source_;
};

struct VersionedFile {
  std::string kind;            // e.g. "forest"
  int version = 0;             // format version of that kind
  nlohmann::json metadata;     // the readable second line
  std::string payload;         // checksummed binary content
};

// Writes file atomically in the layout described above. kind must be one word.
void WriteVersionedFile(const std::filesystem::path& path, const VersionedFile& file);

// Reads a versioned file, checking that it is of expected_kind with a version in
// [1, newest_supported_version] and that its payload is complete and intact.
VersionedFile ReadVersionedFile(const std::filesystem::path& path, std::string_view expected_kind,
                                int newest_supported_version);

}  // namespace handpose
