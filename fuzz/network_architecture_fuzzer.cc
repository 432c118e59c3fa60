// ConvNet architecture JSON files, train-convnet's --architecture (also the metadata of model files).
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_input.h"
#include "handpose/convnet/network_architecture.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("architecture.json");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] { (void)handpose::ReadNetworkArchitectureFile(file.path()); });
  return 0;
}
