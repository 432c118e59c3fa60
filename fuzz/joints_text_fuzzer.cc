// The 14-joint text format: a line a frame of 14 x (u, v, d).
#include <cstddef>
#include <cstdint>

#include "handpose/core/joints_text.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("joints.txt");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] {
    (void)handpose::ReadJointsText(file.path());
  });
  return 0;
}
