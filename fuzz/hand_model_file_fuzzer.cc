// .hand files: a skinned hand model in handpose's versioned binary form.
#include <cstddef>
#include <cstdint>

#include "handpose/model/hand_model_file.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("hand.hand");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] {
    (void)handpose::ReadHandModelFile(file.path());
  });
  return 0;
}
