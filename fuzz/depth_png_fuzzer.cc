// Depth PNGs as every reader of frames takes them: 16-bit grey or NYU's packed RGB, told apart by the file.
#include <cstddef>
#include <cstdint>

#include "handpose/core/depth_png.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("depth.png");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] {
    (void)handpose::ReadDepthPng(file.path());
  });
  return 0;
}
