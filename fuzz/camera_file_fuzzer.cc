// Camera and rig JSON files (one camera's intrinsics; a rig's cameras with their extrinsics), as datasets' cameras.json.
#include <cstddef>
#include <cstdint>

#include "handpose/core/camera_file.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile file("cameras.json");
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] { (void)handpose::ReadCameraFile(file.path()); });
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] { (void)handpose::ReadCameraRigFile(file.path()); });
  return 0;
}
