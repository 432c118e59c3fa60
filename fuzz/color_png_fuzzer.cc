// Colour PNGs (synth's and NYU's RGB frames, label-hands' input).
#include <cstddef>
#include <cstdint>

#include "handpose/core/depth_png.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("rgb.png");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] {
    (void)handpose::ReadColorPng(file.path());
  });
  return 0;
}
