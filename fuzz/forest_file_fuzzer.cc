// Forest files: the trees of a segmentation forest and its training settings.
#include <cstddef>
#include <cstdint>

#include "handpose/forest/decision_forest.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("forest.bin");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] {
    (void)handpose::ReadForestFile(file.path());
  });
  return 0;
}
