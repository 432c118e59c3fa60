// Rigged hand meshes through the model loader (assimp): COLLADA, glTF and binary glTF, the formats
// make-hand-model takes, chosen by the input's first bytes. Inputs are capped at 64 KiB so that the
// finding is the project's handling of what assimp returns, not assimp's time on a large scene.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz/fuzz_input.h"
#include "handpose/model/load_skinned_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const handpose::fuzz::InputFile collada("hand.dae");
  static const handpose::fuzz::InputFile gltf("hand.gltf");
  static const handpose::fuzz::InputFile glb("hand.glb");
  if (size > 64 * 1024) return -1;  // not added to the corpus
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const handpose::fuzz::InputFile& file = binary ? glb : (size > 0 && data[0] == '{') ? gltf : collada;
  file.Write(data, size);
  handpose::fuzz::ExpectReadOrFileError(file.path(), [&] { (void)handpose::LoadSkinnedMesh(file.path()); });
  return 0;
}
