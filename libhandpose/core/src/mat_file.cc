#include "handpose/core/mat_file.h"

#include <matio.h>
#include <zlib.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <memory>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"

namespace handpose {
namespace {

// matio reports problems on stderr through its logger; handpose reports them as exceptions instead.
void SilenceMatioLog(int, char*) {}

struct MatCloser {
  void operator()(mat_t* mat) const { Mat_Close(mat); }
};
struct VarFreer {
  void operator()(matvar_t* var) const { Mat_VarFree(var); }
};
using MatHandle = std::unique_ptr<mat_t, MatCloser>;
using VarHandle = std::unique_ptr<matvar_t, VarFreer>;

// Inflates the compressed element of `bytes` bytes at the stream's position into a small scratch buffer
// and checks that its zlib stream ends where the element does with a matching Adler-32 checksum:
// matio does not verify the checksum, so damaged data would otherwise be read as numbers.
void CheckCompressedElement(std::ifstream& in, std::uint64_t bytes, const std::filesystem::path& path,
                            int element) {
  z_stream stream{};
  if (inflateInit(&stream) != Z_OK) ThrowFileError(path, "cannot start zlib to check element " + std::to_string(element));
  std::vector<unsigned char> input(64 * 1024);
  std::vector<unsigned char> output(256 * 1024);
  int status = Z_OK;
  std::uint64_t left = bytes;
  while (status != Z_STREAM_END && left > 0) {
    const std::size_t chunk = static_cast<std::size_t>(std::min<std::uint64_t>(left, input.size()));
    in.read(reinterpret_cast<char*>(input.data()), static_cast<std::streamsize>(chunk));
    if (!in) break;
    left -= chunk;
    stream.next_in = input.data();
    stream.avail_in = static_cast<uInt>(chunk);
    do {
      stream.next_out = output.data();
      stream.avail_out = static_cast<uInt>(output.size());
      status = inflate(&stream, Z_NO_FLUSH);
    } while (status == Z_OK && (stream.avail_in > 0 || stream.avail_out == 0));
    if (status != Z_OK && status != Z_STREAM_END && status != Z_BUF_ERROR) break;
  }
  const bool ended = status == Z_STREAM_END;
  inflateEnd(&stream);
  if (!ended) {
    ThrowFileError(path, "damaged: the compressed data of element " + std::to_string(element) +
                             " does not inflate to a whole zlib stream with a matching checksum");
  }
}

// Refuses what is not a little-endian level-5 file. matio reads a level-5 file whose last compressed variable lost only its zlib trailer, or whose
// compressed data is damaged, without complaint. Walking the top-level element tags (type and byte
// count, after the 128-byte header) finds any element that runs past the end of the file, and
// inflating each compressed one checks its data, before matio is asked for data.
void CheckLevel5Structure(const std::filesystem::path& path) {
  constexpr std::uint64_t kHeaderSize = 128;
  constexpr std::uint64_t kTagSize = 8;
  constexpr std::uint32_t kMiCompressed = 15;
  std::ifstream in(path, std::ios::binary);
  const std::uint64_t size = std::filesystem::file_size(path);
  if (size < kHeaderSize) ThrowFileError(path, "too short for a MATLAB .mat file (" + std::to_string(size) + " bytes)");
  char header[kHeaderSize];
  in.read(header, kHeaderSize);
  // Only little-endian level 5 (MATLAB's -v6 and -v7, NYU's files): matio would size allocations by
  // the unchecked counts of a v4 file, and its v7.3 files are HDF5, a parser of their own.
  const bool level5 = header[126] == 'I' && header[127] == 'M' && header[124] == 0 && header[125] == 1;
  if (!level5) ThrowFileError(path, "not a level-5 MATLAB .mat file (save it with -v7; v4 and v7.3 files are not read)");
  std::uint64_t offset = kHeaderSize;
  int element = 0;
  while (offset < size) {
    ++element;
    if (size - offset < kTagSize) ThrowFileError(path, "truncated inside the tag of element " + std::to_string(element));
    std::uint32_t tag[2];
    in.seekg(static_cast<std::streamoff>(offset));
    in.read(reinterpret_cast<char*>(tag), sizeof(tag));
    const std::uint64_t bytes = tag[1];
    const std::uint64_t padded = tag[0] == kMiCompressed ? bytes : (bytes + 7) / 8 * 8;
    if (bytes > size - offset - kTagSize) {
      ThrowFileError(path, "truncated: element " + std::to_string(element) + " declares " + std::to_string(bytes) +
                               " bytes, the file ends after " + std::to_string(size - offset - kTagSize));
    }
    if (tag[0] == kMiCompressed) CheckCompressedElement(in, bytes, path, element);
    offset += kTagSize + std::min(padded, size - offset - kTagSize);
  }
}

MatHandle OpenForReading(const std::filesystem::path& path) {
  Mat_LogInitFunc("handpose", SilenceMatioLog);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) ThrowFileError(path, "no such file");
  CheckLevel5Structure(path);
  MatHandle mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) ThrowFileError(path, "not a readable MATLAB .mat file");
  return mat;
}

VarHandle ReadVariable(mat_t* mat, const std::filesystem::path& path, const std::string& name) {
  VarHandle info(Mat_VarReadInfo(mat, name.c_str()));
  if (!info) ThrowFileError(path, "has no variable '" + name + "'");
  info.reset();
  Mat_Rewind(mat);
  VarHandle var(Mat_VarRead(mat, name.c_str()));
  if (!var) ThrowFileError(path, "variable '" + name + "' cannot be read (truncated or damaged file)");
  return var;
}

std::vector<std::size_t> Dims(const matvar_t* var) {
  return std::vector<std::size_t>(var->dims, var->dims + var->rank);
}

template <typename T>
void CopyAsDouble(const void* data, std::size_t count, std::vector<double>& out) {
  const T* values = static_cast<const T*>(data);
  out.assign(values, values + count);
}

std::string CharArrayText(const matvar_t* var) {
  std::size_t count = 1;
  for (int i = 0; i < var->rank; ++i) count *= var->dims[i];
  std::string text;
  if (var->data == nullptr) return text;
  if (var->data_type == MAT_T_UINT16 || var->data_type == MAT_T_UTF16) {
    const auto* chars = static_cast<const std::uint16_t*>(var->data);
    for (std::size_t i = 0; i < count; ++i) text += static_cast<char>(chars[i] < 128 ? chars[i] : '?');
  } else {
    text.assign(static_cast<const char*>(var->data), count);
  }
  return text;
}

}  // namespace

std::size_t MatArray::Count() const {
  std::size_t count = 1;
  for (std::size_t d : dims) count *= d;
  return dims.empty() ? 0 : count;
}

std::size_t MatArray::Index(const std::vector<std::size_t>& subscript) const {
  std::size_t index = 0;
  std::size_t stride = 1;
  for (std::size_t i = 0; i < dims.size(); ++i) {
    index += (i < subscript.size() ? subscript[i] : 0) * stride;
    stride *= dims[i];
  }
  return index;
}

std::vector<std::string> ListMatVariables(const std::filesystem::path& path) {
  MatHandle mat = OpenForReading(path);
  std::vector<std::string> names;
  while (VarHandle var{Mat_VarReadNextInfo(mat.get())}) {
    if (var->name) names.emplace_back(var->name);
  }
  return names;
}

MatArray ReadMatArray(const std::filesystem::path& path, const std::string& name) {
  MatHandle mat = OpenForReading(path);
  VarHandle var = ReadVariable(mat.get(), path, name);
  if (var->isComplex) ThrowFileError(path, "variable '" + name + "' is complex, expected real numbers");
  MatArray array;
  array.dims = Dims(var.get());
  const std::size_t count = array.Count();
  if (count > 0 && var->data == nullptr) ThrowFileError(path, "variable '" + name + "' has no data");
  if (var->nbytes != count * static_cast<std::size_t>(var->data_size)) {
    ThrowFileError(path, "variable '" + name + "' holds " + std::to_string(var->nbytes) + " bytes, its dimensions need " +
                             std::to_string(count * static_cast<std::size_t>(var->data_size)));
  }
  switch (var->class_type) {
    case MAT_C_DOUBLE: CopyAsDouble<double>(var->data, count, array.data); break;
    case MAT_C_SINGLE: CopyAsDouble<float>(var->data, count, array.data); break;
    case MAT_C_INT8: CopyAsDouble<std::int8_t>(var->data, count, array.data); break;
    case MAT_C_UINT8: CopyAsDouble<std::uint8_t>(var->data, count, array.data); break;
    case MAT_C_INT16: CopyAsDouble<std::int16_t>(var->data, count, array.data); break;
    case MAT_C_UINT16: CopyAsDouble<std::uint16_t>(var->data, count, array.data); break;
    case MAT_C_INT32: CopyAsDouble<std::int32_t>(var->data, count, array.data); break;
    case MAT_C_UINT32: CopyAsDouble<std::uint32_t>(var->data, count, array.data); break;
    case MAT_C_INT64: CopyAsDouble<std::int64_t>(var->data, count, array.data); break;
    case MAT_C_UINT64: CopyAsDouble<std::uint64_t>(var->data, count, array.data); break;
    default: ThrowFileError(path, "variable '" + name + "' is not a numeric array");
  }
  return array;
}

std::vector<std::string> ReadMatStrings(const std::filesystem::path& path, const std::string& name) {
  MatHandle mat = OpenForReading(path);
  VarHandle var = ReadVariable(mat.get(), path, name);
  if (var->class_type != MAT_C_CELL) ThrowFileError(path, "variable '" + name + "' is not a cell array");
  std::size_t count = 1;
  for (int i = 0; i < var->rank; ++i) count *= var->dims[i];
  std::vector<std::string> strings;
  for (std::size_t i = 0; i < count; ++i) {
    const matvar_t* cell = Mat_VarGetCell(var.get(), static_cast<int>(i));
    if (cell == nullptr || cell->class_type != MAT_C_CHAR) {
      ThrowFileError(path, "variable '" + name + "' cell " + std::to_string(i) + " is not a string");
    }
    strings.push_back(CharArrayText(cell));
  }
  return strings;
}

void WriteMatFile(const std::filesystem::path& path, const std::vector<MatVariable>& variables) {
  Mat_LogInitFunc("handpose", SilenceMatioLog);
  WriteFileThroughTemporary(path, [&](const std::filesystem::path& temporary) {
    MatHandle mat(Mat_CreateVer(temporary.c_str(), "MATLAB 5.0 MAT-file, written by handpose", MAT_FT_MAT5));
    if (!mat) ThrowFileError(path, "cannot create .mat file");
    for (const MatVariable& variable : variables) {
      VarHandle var;
      if (!variable.strings.empty()) {
        std::size_t cell_dims[2] = {1, variable.strings.size()};
        var.reset(Mat_VarCreate(variable.name.c_str(), MAT_C_CELL, MAT_T_CELL, 2, cell_dims, nullptr, 0));
        for (std::size_t i = 0; i < variable.strings.size(); ++i) {
          const std::string& text = variable.strings[i];
          std::size_t text_dims[2] = {1, text.size()};
          // MAT_F_DONT_COPY_DATA is not used: matio copies the characters, so the cell owns them.
          matvar_t* chars = Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UTF8, 2, text_dims,
                                          const_cast<char*>(text.data()), 0);
          Mat_VarSetCell(var.get(), static_cast<int>(i), chars);
        }
      } else {
        const MatArray& array = variable.array;
        if (array.data.size() != array.Count()) {
          ThrowFileError(path, "variable '" + variable.name + "': data size does not match its dimensions");
        }
        std::vector<std::size_t> dims = array.dims;
        var.reset(Mat_VarCreate(variable.name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, static_cast<int>(dims.size()),
                                dims.data(), const_cast<double*>(array.data.data()), MAT_F_DONT_COPY_DATA));
      }
      if (!var || Mat_VarWrite(mat.get(), var.get(), MAT_COMPRESSION_ZLIB) != 0) {
        ThrowFileError(path, "cannot write variable '" + variable.name + "'");
      }
    }
  });
}

}  // namespace handpose
