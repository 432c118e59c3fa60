// Keypoint definition CSV files, as ../shared/data's nyu_keypoints.csv.
#include <cstddef>
#include <cstdint>

#include "handpose/model/hand_keypoints.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("keypoints.csv");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] {
    (void)handpose::ReadKeypointDefinitions(file.path());
  });
  return 0;
}
