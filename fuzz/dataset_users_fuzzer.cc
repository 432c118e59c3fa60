// Datasets' manifest.json, whose users (their frames and hand shape) fit-dataset reads.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_input.h"
#include "handpose/model/dataset_users.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("manifest.json");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] { (void)handpose::ReadDatasetUsers(file.path()); });
  return 0;
}
