// NYU's joint_data.mat: joint names and the uvd and xyz keypoints of every camera and frame.
#include <cstddef>
#include <cstdint>

#include "handpose/core/nyu_mat_files.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("joint_data.mat");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] {
    (void)handpose::ReadNyuJointData(file.path());
  });
  return 0;
}
