#include "handpose/model/check_gltf_structure.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/model/load_skinned_mesh.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

// The smallest skinned glTF, fuzz/corpus's seed: a tetrahedron skinned to one joint.
nlohmann::json Tetrahedron() {
  return nlohmann::json::parse(ReadFileText(testing::SourceDir() / "fuzz/corpus/skinned_mesh_fuzzer/tetrahedron.gltf"));
}

std::string ErrorOf(const testing::TempDir& dir, const nlohmann::json& gltf) {
  testing::WriteBytes(dir / "hand.gltf", gltf.dump());
  try {
    CheckGltfStructure(dir / "hand.gltf");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(CheckGltfStructure, AWholeFilePassesAndLoads) {
  testing::TempDir dir;
  EXPECT_EQ(ErrorOf(dir, Tetrahedron()), "");
  EXPECT_EQ(LoadSkinnedMesh(dir / "hand.gltf").skinned.vertex_count(), 4);
}

// Each of these crashed assimp's importer (or would index past an array) before the check.
TEST(CheckGltfStructure, MissingFieldsAndIndicesPastTheirArraysAreErrors) {
  testing::TempDir dir;
  struct Case {
    std::string pointer;  // JSON pointer of the field to change
    nlohmann::json value;  // null: remove the field
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"/accessors/0/componentType", nullptr, "accessors[0] has no componentType"},
      {"/skins/0/inverseBindMatrices", 9, "skins[0] inverseBindMatrices must index one of 5"},
      {"/skins/0/joints", nlohmann::json::array({7}), "skins[0].joints must index one of 2"},
      {"/nodes/0/mesh", 3, "nodes[0] mesh must index one of 1"},
      {"/bufferViews/4/byteLength", 4000, "bufferViews[4] runs past the end of buffer 0"},
      {"/accessors/0/count", 400, "accessors[0] runs past the end of bufferView 0"},
      {"/accessors/2/type", "VEC5", "accessors[2] type must be"},
      {"/meshes/0/primitives/0/attributes/POSITION", 11, "attribute POSITION is no accessor"},
      {"/scene", 2, "hand.gltf: glTF scene must index one of 1"},
      {"/skins/0/inverseBindMatrices", nullptr, "skins[0] has no inverseBindMatrices"},
      {"/skins/0/inverseBindMatrices", 3, "skins[0] inverseBindMatrices must be float MAT4s, one a joint"},
      {"/meshes/0/primitives/0/attributes/WEIGHTS_0", 4, "attribute WEIGHTS_0 holds another count than POSITION"},
      {"/meshes/0/primitives/0/indices", 0, "indices must be unsigned SCALAR integers"},
  };
  for (const Case& c : cases) {
    nlohmann::json gltf = Tetrahedron();
    const nlohmann::json::json_pointer pointer(c.pointer);
    if (c.value.is_null()) {
      gltf[pointer.parent_pointer()].erase(pointer.back());
    } else {
      gltf[pointer] = c.value;
    }
    const std::string message = ErrorOf(dir, gltf);
    EXPECT_NE(message.find("hand.gltf: glTF "), std::string::npos) << c.pointer << ": " << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.pointer << ": " << message;
  }
}

TEST(CheckGltfStructure, BinaryHeadersAreChecked) {
  testing::TempDir dir;
  testing::WriteBytes(dir / "hand.glb", std::string("glTF\x01\0\0\0", 8) + std::string(40, '\0'));
  EXPECT_THROW(CheckGltfStructure(dir / "hand.glb"), Error);
  testing::WriteBytes(dir / "short.glb", "glTF");
  EXPECT_THROW(CheckGltfStructure(dir / "short.glb"), Error);
  testing::WriteBytes(dir / "hand.dae", "<COLLADA/>");  // not glTF: left to the importer
  EXPECT_NO_THROW(CheckGltfStructure(dir / "hand.dae"));
}

}  // namespace
}  // namespace handpose
