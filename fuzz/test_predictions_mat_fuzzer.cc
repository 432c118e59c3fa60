// NYU's test_predictions.mat, the paper's own ConvNet output that evaluate compares against.
#include <cstddef>
#include <cstdint>

#include "handpose/core/nyu_mat_files.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("test_predictions.mat");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] {
    (void)handpose::ReadNyuPredictions(file.path());
  });
  return 0;
}
