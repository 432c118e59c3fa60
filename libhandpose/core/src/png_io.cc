#include "handpose/core/png_io.h"

#include <csetjmp>
#include <cstring>
#include <string>
#include <vector>

#include <png.h>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"

namespace handpose {
namespace {

// libpng reports errors by longjmp. The callbacks below record the message in this plain struct and
// jump back to the setjmp in the C-style functions Decode/Encode, which hold no C++ objects with
// destructors across the jump; the C++ callers then throw.
struct PngErrorState {
  std::jmp_buf jump;
  char message[256];
};

void OnPngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof(state->message), "%s", message);
  std::longjmp(state->jump, 1);
}

void OnPngWarning(png_structp, png_const_charp) {}

struct MemoryReader {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t offset;
};

void ReadFromMemory(png_structp png, png_bytep out, png_size_t length) {
  auto* reader = static_cast<MemoryReader*>(png_get_io_ptr(png));
  if (length > reader->size - reader->offset) png_error(png, "file is truncated");
  std::memcpy(out, reader->data + reader->offset, length);
  reader->offset += length;
}

struct DecodedHeader {
  png_uint_32 width;
  png_uint_32 height;
  int channels;
  int bit_depth;
};

// Reads the header and applies the transformations that reduce every PNG to grey, RGB or RGBA at 8
// or 16 bits in host byte order. Returns false with state.message set on error.
bool DecodeHeader(png_structp png, png_infop info, PngErrorState& state, DecodedHeader& header) {
  if (setjmp(state.jump)) return false;
  png_read_info(png, info);
  const int color_type = png_get_color_type(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (color_type == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
  if (bit_depth == 16) png_set_swap(png);  // PNG stores 16-bit samples big-endian
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  header.width = png_get_image_width(png, info);
  header.height = png_get_image_height(png, info);
  header.channels = png_get_channels(png, info);
  header.bit_depth = png_get_bit_depth(png, info);
  return true;
}

bool DecodeRows(png_structp png, png_infop info, PngErrorState& state, png_bytepp rows) {
  if (setjmp(state.jump)) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

struct MemoryWriter {
  std::string bytes;
};

void WriteToMemory(png_structp png, png_bytep data, png_size_t length) {
  static_cast<MemoryWriter*>(png_get_io_ptr(png))->bytes.append(reinterpret_cast<const char*>(data), length);
}

void FlushMemory(png_structp) {}

bool Encode(png_structp png, png_infop info, PngErrorState& state, const png_uint_32 width,
            const png_uint_32 height, int bit_depth, int color_type, png_bytepp rows) {
  if (setjmp(state.jump)) return false;
  png_set_IHDR(png, info, width, height, bit_depth, color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Depth images compress well with the default filters; level 3 is several times faster than 9
  // for a few percent larger files.
  png_set_compression_level(png, 3);
  png_write_info(png, info);
  if (bit_depth == 16) png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

}  // namespace

cv::Mat ReadPng(const std::filesystem::path& path) {
  const std::vector<std::uint8_t> bytes = ReadFileBytes(path);
  constexpr std::size_t kSignatureSize = 8;
  if (bytes.size() < kSignatureSize || png_sig_cmp(bytes.data(), 0, kSignatureSize) != 0) {
    ThrowFileError(path, bytes.empty() ? "empty file, expected a PNG image" : "not a PNG image");
  }
  PngErrorState state{};
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, OnPngError, OnPngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    ThrowFileError(path, "out of memory creating a PNG decoder");
  }
  MemoryReader reader{bytes.data(), bytes.size(), 0};
  png_set_read_fn(png, &reader, ReadFromMemory);

  DecodedHeader header{};
  cv::Mat image;
  std::vector<png_bytep> rows;
  bool ok = DecodeHeader(png, info, state, header);
  if (ok) {
    const int depth = header.bit_depth == 16 ? CV_16U : CV_8U;
    image.create(static_cast<int>(header.height), static_cast<int>(header.width),
                 CV_MAKETYPE(depth, header.channels));
    rows.resize(header.height);
    for (png_uint_32 y = 0; y < header.height; ++y) rows[y] = image.ptr<png_byte>(static_cast<int>(y));
    ok = DecodeRows(png, info, state, rows.data());
  }
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) ThrowFileError(path, std::string("corrupt or truncated PNG: ") + state.message);
  return image;
}

void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  CheckInput(!image.empty(), path.string(), "cannot write an empty image");
  const int depth = image.depth();
  const int channels = image.channels();
  CheckInput(depth == CV_8U || depth == CV_16U, path.string(), "PNG holds 8- or 16-bit unsigned images only");
  int color_type = 0;
  switch (channels) {
    case 1: color_type = PNG_COLOR_TYPE_GRAY; break;
    case 3: color_type = PNG_COLOR_TYPE_RGB; break;
    case 4: color_type = PNG_COLOR_TYPE_RGB_ALPHA; break;
    default: ThrowFileError(path, "PNG holds 1, 3 or 4 channels, image has " + std::to_string(channels));
  }
  PngErrorState state{};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, OnPngError, OnPngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    ThrowFileError(path, "out of memory creating a PNG encoder");
  }
  MemoryWriter writer;
  png_set_write_fn(png, &writer, WriteToMemory, FlushMemory);
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  for (int y = 0; y < image.rows; ++y) rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.ptr<png_byte>(y));
  const bool ok = Encode(png, info, state, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows),
                         depth == CV_16U ? 16 : 8, color_type, rows.data());
  png_destroy_write_struct(&png, &info);
  if (!ok) ThrowFileError(path, std::string("PNG encoding failed: ") + state.message);
  WriteFileAtomically(path, writer.bytes);
}

}  // namespace handpose
