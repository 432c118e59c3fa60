// Coefficient files: 42 pose coefficients a line (synth's --poses, hand-model's input).
#include <cstddef>
#include <cstdint>

#include "handpose/model/pose_file.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("poses.txt");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] {
    (void)handpose::ReadPoseFile(file.path());
  });
  return 0;
}
