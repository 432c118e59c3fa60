// LibHand's pose files (a rotation and the joints' bend, side and twist).
#include <cstddef>
#include <cstdint>

#include "handpose/model/libhand_pose.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("pose.yml");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] {
    (void)handpose::ReadLibHandPose(file.path());
  });
  return 0;
}
