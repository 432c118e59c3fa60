// NYU's frame lists: one relative path a line.
#include <cstddef>
#include <cstdint>

#include "handpose/core/nyu_dataset.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("frames.txt");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] {
    (void)handpose::ReadFrameList(file.path());
  });
  return 0;
}
