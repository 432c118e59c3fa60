// ConvNet model files, versions 1 (float32) and 2 (int8 fully connected weights), with their JSON metadata.
#include <cstddef>
#include <cstdint>

#include "handpose/convnet/convnet_model_file.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("convnet.bin");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] {
    (void)handpose::ReadConvNetFile(file.path());
  });
  return 0;
}
