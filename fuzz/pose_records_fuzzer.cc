// poses.jsonl, the tracker'"s
#include <cstddef>
#include <cstdint>

#include "handpose/ik/pose_record.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("poses.jsonl");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] {
    (void)handpose::ReadPoseRecords(file.path());
  });
  return 0;
}
