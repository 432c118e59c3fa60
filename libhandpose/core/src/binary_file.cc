#include "handpose/core/binary_file.h"

#include <bit>
#include <sstream>

#include <zlib.h>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/json_error_text.h"

namespace handpose {

static_assert(std::endian::native == std::endian::little,
              "handpose's binary files are little-endian and are read without byte swapping");

namespace {

constexpr std::string_view kMagic = "handpose";

std::uint32_t Crc32(std::string_view bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes a uInt length: feed large payloads in pieces.
  constexpr std::size_t kPiece = 1u << 30;
  for (std::size_t offset = 0; offset < bytes.size(); offset += kPiece) {
    const std::size_t n = std::min(kPiece, bytes.size() - offset);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + offset), static_cast<uInt>(n));
  }
  return static_cast<std::uint32_t>(crc);
}

// Splits off the text up to the next '\n', or throws naming what was being read.
std::string_view TakeLine(std::string_view& rest, const std::filesystem::path& path, std::string_view what) {
  const std::size_t end = rest.find('\n');
  if (end == std::string_view::npos) ThrowFileError(path, "truncated: no end of line after the " + std::string(what));
  std::string_view line = rest.substr(0, end);
  rest.remove_prefix(end + 1);
  return line;
}

}  // namespace

void BinaryWriter::WriteString(std::string_view text) {
  Write<std::uint64_t>(text.size());
  Append(text.data(), text.size());
}

void BinaryWriter::Append(const void* data, std::size_t size) {
  bytes_.append(static_cast<const char*>(data), size);
}

BinaryReader::BinaryReader(std::string_view bytes, std::string source)
    : bytes_(bytes), source_(std::move(source)) {}

std::string BinaryReader::ReadString(std::string_view field) {
  const std::uint64_t length = Read<std::uint64_t>(field);
  CheckMaxLength(field, length, remaining());
  std::string text(length, '\0');
  Take(text.data(), length, field);
  return text;
}

std::string_view BinaryReader::ReadBytes(std::size_t size, std::string_view field) {
  if (size > remaining()) Take(nullptr, size, field);  // throws with the usual message
  const std::string_view view = bytes_.substr(offset_, size);
  offset_ += size;
  return view;
}

void BinaryReader::ExpectEnd() const {
  if (offset_ != bytes_.size()) {
    throw Error(source_ + ": " + std::to_string(bytes_.size() - offset_) +
                " unexpected bytes after the last field");
  }
}

void BinaryReader::Take(void* out, std::size_t size, std::string_view field) {
  if (size > bytes_.size() - offset_) {
    throw Error(source_ + ": truncated while reading '" + std::string(field) + "' (needs " +
                std::to_string(size) + " bytes at offset " + std::to_string(offset_) + ", " +
                std::to_string(bytes_.size() - offset_) + " left)");
  }
  if (size > 0) std::memcpy(out, bytes_.data() + offset_, size);
  offset_ += size;
}

void BinaryReader::CheckLength(std::string_view field, std::uint64_t stored, std::uint64_t expected) const {
  if (stored != expected) {
    throw Error(source_ + ": '" + std::string(field) + "' has " + std::to_string(stored) +
                " elements, expected " + std::to_string(expected));
  }
}

void BinaryReader::CheckMaxLength(std::string_view field, std::uint64_t stored, std::uint64_t max_length) const {
  if (stored > max_length) {
    throw Error(source_ + ": '" + std::string(field) + "' claims " + std::to_string(stored) +
                " elements, more than the " + std::to_string(max_length) + " possible");
  }
}

void WriteVersionedFile(const std::filesystem::path& path, const VersionedFile& file) {
  CheckInput(!file.kind.empty() && file.kind.find_first_of(" \n\t") == std::string::npos,
             path.string(), "file kind must be one non-empty word");
  CheckInput(file.version >= 1, path.string(), "file version must be at least 1");
  const std::string header = std::string(kMagic) + " " + file.kind + " " + std::to_string(file.version) + "\n" +
                             (file.metadata.is_null() ? nlohmann::json::object() : file.metadata).dump() + "\n";
  BinaryWriter size;
  size.Write<std::uint64_t>(file.payload.size());
  BinaryWriter checksum;
  checksum.Write<std::uint32_t>(Crc32(file.payload));
  WriteFileAtomically(path, {header, size.bytes(), file.payload, checksum.bytes()});
}

VersionedFile ReadVersionedFile(const std::filesystem::path& path, std::string_view expected_kind,
                                int newest_supported_version) {
  const std::string bytes = ReadFileText(path);
  std::string_view rest = bytes;
  if (!rest.starts_with(std::string(kMagic) + " ")) {
    ThrowFileError(path, "not a handpose file (expected a first line 'handpose " + std::string(expected_kind) +
                             " <version>')");
  }
  VersionedFile file;
  {
    std::istringstream header{std::string(TakeLine(rest, path, "header"))};
    std::string magic;
    header >> magic >> file.kind >> file.version;
    if (!header || file.version < 1) ThrowFileError(path, "malformed header line");
  }
  if (file.kind != expected_kind) {
    ThrowFileError(path, "is a handpose '" + file.kind + "' file, expected '" + std::string(expected_kind) + "'");
  }
  if (file.version > newest_supported_version) {
    ThrowFileError(path, "'" + file.kind + "' format version " + std::to_string(file.version) +
                             " is newer than this build reads (up to " +
                             std::to_string(newest_supported_version) + ")");
  }
  const std::string_view metadata_line = TakeLine(rest, path, "metadata");
  try {
    file.metadata = nlohmann::json::parse(metadata_line);
  } catch (const nlohmann::json::exception& e) {
    ThrowFileError(path, std::string("malformed metadata line: ") + JsonErrorText(e));
  }
  BinaryReader reader(rest, path.string());
  const auto size = reader.Read<std::uint64_t>("payload size");
  constexpr std::size_t kChecksumSize = sizeof(std::uint32_t);
  if (reader.remaining() < kChecksumSize || size > reader.remaining() - kChecksumSize) {
    ThrowFileError(path, "truncated: payload of " + std::to_string(size) + " bytes and its checksum expected, " +
                             std::to_string(reader.remaining()) + " bytes present");
  }
  file.payload = std::string(reader.ReadBytes(size, "payload"));
  const auto stored_crc = reader.Read<std::uint32_t>("checksum");
  if (reader.remaining() != 0) {
    ThrowFileError(path, std::to_string(reader.remaining()) + " unexpected bytes after the checksum");
  }
  if (stored_crc != Crc32(file.payload)) ThrowFileError(path, "checksum mismatch: the file is damaged");
  return file;
}

}  // namespace handpose
