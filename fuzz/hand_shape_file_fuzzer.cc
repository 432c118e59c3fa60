// Hand shape files, which fit-dataset --shape reads.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_input.h"
#include "handpose/model/hand_shape_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("shape.json");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] { (void)handpose::ReadHandShapeFile(file.path()); });
  return 0;
}
