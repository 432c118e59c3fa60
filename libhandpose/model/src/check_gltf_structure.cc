#include "handpose/model/check_gltf_structure.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/json_error_text.h"

namespace handpose {
namespace {

using Json = nlohmann::json;

class GltfChecker {
 public:
  GltfChecker(const Json& root, const std::filesystem::path& path) : root_(root), path_(path) {}

  void Check() {
    if (!root_.is_object()) Fail("", "is not a JSON object");
    const Json& asset = Required(root_, "asset", "");
    if (!asset.is_object() || !asset.contains("version") || !asset["version"].is_string()) Fail("asset", "needs a version string");
    const std::size_t buffers = Count("buffers"), views = Count("bufferViews"), accessors = Count("accessors"),
                      meshes = Count("meshes"), nodes = Count("nodes"), skins = Count("skins"),
                      materials = Count("materials"), textures = Count("textures"), images = Count("images"),
                      samplers = Count("samplers"), cameras = Count("cameras");
    std::vector<std::int64_t> buffer_bytes, view_bytes;
    ForEach("buffers", [&](const Json& buffer, const std::string& at) {
      buffer_bytes.push_back(Integer(buffer, "byteLength", at, 1, true));
      if (buffer.contains("uri") && !buffer["uri"].is_string()) Fail(at, "uri must be a string");
    });
    ForEach("bufferViews", [&](const Json& view, const std::string& at) {
      const std::size_t buffer = Index(view, "buffer", buffers, at, true);
      const std::int64_t offset = Integer(view, "byteOffset", at, 0, false);
      const std::int64_t length = Integer(view, "byteLength", at, 1, true);
      if (view.contains("byteStride")) Integer(view, "byteStride", at, 4, true, 252);
      if (offset + length > buffer_bytes[buffer]) Fail(at, "runs past the end of buffer " + std::to_string(buffer));
      view_bytes.push_back(length);
    });
    ForEach("accessors", [&](const Json& accessor, const std::string& at) {
      const std::int64_t type = Integer(accessor, "componentType", at, 5120, true, 5126);
      if (type == 5124) Fail(at, "componentType 5124 is not a glTF component type");
      const std::int64_t count = Integer(accessor, "count", at, 1, true, std::int64_t{1} << 32);
      const Json& kind = Required(accessor, "type", at);
      static const std::vector<std::pair<std::string, int>> kTypes = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                                                      {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
      int components = 0;
      for (const auto& [name, n] : kTypes) {
        if (kind.is_string() && kind.get<std::string>() == name) components = n;
      }
      if (components == 0) Fail(at, "type must be SCALAR, VEC2-4 or MAT2-4");
      if (accessor.contains("sparse")) Fail(at, "is sparse; handpose reads dense accessors only");
      if (!accessor.contains("bufferView")) return;
      const std::size_t view = Index(accessor, "bufferView", views, at, true);
      const std::int64_t offset = Integer(accessor, "byteOffset", at, 0, false);
      const std::int64_t component_bytes = (type == 5120 || type == 5121) ? 1 : (type == 5122 || type == 5123) ? 2 : 4;
      const std::int64_t element = component_bytes * components;
      const Json& view_json = root_["bufferViews"][view];
      const std::int64_t stride = view_json.contains("byteStride") ? view_json["byteStride"].get<std::int64_t>() : element;
      if (offset + (count - 1) * stride + element > view_bytes[view]) {
        Fail(at, "runs past the end of bufferView " + std::to_string(view));
      }
    });
    ForEach("meshes", [&](const Json& mesh, const std::string& at) {
      const Json& primitives = Required(mesh, "primitives", at);
      if (!primitives.is_array() || primitives.empty()) Fail(at, "needs a non-empty primitives array");
      for (std::size_t p = 0; p < primitives.size(); ++p) {
        const std::string where = at + ".primitives[" + std::to_string(p) + "]";
        const Json& primitive = primitives[p];
        if (!primitive.is_object()) Fail(where, "is not an object");
        const Json& attributes = Required(primitive, "attributes", where);
        if (!attributes.is_object() || attributes.empty()) Fail(where, "needs attributes");
        for (const auto& [name, value] : attributes.items()) {
          if (!value.is_number_unsigned() || value.get<std::uint64_t>() >= accessors) Fail(where, "attribute " + name + " is no accessor");
        }
        // Every attribute holds one element a vertex; the importer reads them by POSITION's count.
        const std::size_t position = Index(attributes, "POSITION", accessors, where + ".attributes", true);
        const Json& count = root_["accessors"][position]["count"];
        for (const auto& [name, value] : attributes.items()) {
          if (root_["accessors"][value.get<std::size_t>()]["count"] != count) Fail(where, "attribute " + name + " holds another count than POSITION");
        }
        if (primitive.contains("indices")) {
          const Json& indices = root_["accessors"][Index(primitive, "indices", accessors, where, true)];
          const std::int64_t type = indices["componentType"].get<std::int64_t>();
          if (indices["type"] != "SCALAR" || (type != 5121 && type != 5123 && type != 5125)) {
            Fail(where, "indices must be unsigned SCALAR integers");
          }
        }
        Index(primitive, "material", materials, where, false);
        if (primitive.contains("targets")) Fail(where, "has morph targets; handpose reads skinned meshes only");
      }
    });
    ForEach("nodes", [&](const Json& node, const std::string& at) {
      Index(node, "mesh", meshes, at, false);
      Index(node, "skin", skins, at, false);
      Index(node, "camera", cameras, at, false);
      if (node.contains("children")) IndexArray(node["children"], nodes, at + ".children", false);
      if (node.contains("matrix") && (!node["matrix"].is_array() || node["matrix"].size() != 16)) Fail(at, "matrix must hold 16 numbers");
    });
    ForEach("skins", [&](const Json& skin, const std::string& at) {
      IndexArray(Required(skin, "joints", at), nodes, at + ".joints", true);
      // Optional in glTF (identities then), but the importer dereferences them, and a hand's bind
      // pose is in them.
      const Json& matrices = root_["accessors"][Index(skin, "inverseBindMatrices", accessors, at, true)];
      if (matrices["type"] != "MAT4" || matrices["componentType"] != 5126 || matrices["count"] != skin["joints"].size()) {
        Fail(at, "inverseBindMatrices must be float MAT4s, one a joint");
      }
      Index(skin, "skeleton", nodes, at, false);
    });
    ForEach("scenes", [&](const Json& scene, const std::string& at) {
      if (scene.contains("nodes")) IndexArray(scene["nodes"], nodes, at + ".nodes", false);
    });
    Index(root_, "scene", Count("scenes"), "", false);
    ForEach("textures", [&](const Json& texture, const std::string& at) {
      Index(texture, "source", images, at, false);
      Index(texture, "sampler", samplers, at, false);
    });
    ForEach("images", [&](const Json& image, const std::string& at) { Index(image, "bufferView", views, at, false); });
    ForEach("materials", [&](const Json& material, const std::string& at) {
      for (const char* slot : {"normalTexture", "occlusionTexture", "emissiveTexture"}) {
        if (material.contains(slot)) Index(material[slot], "index", textures, at + "." + slot, true);
      }
      if (material.contains("pbrMetallicRoughness")) {
        const Json& pbr = material["pbrMetallicRoughness"];
        for (const char* slot : {"baseColorTexture", "metallicRoughnessTexture"}) {
          if (pbr.is_object() && pbr.contains(slot)) Index(pbr[slot], "index", textures, at + "." + slot, true);
        }
      }
    });
    if (root_.contains("animations")) Fail("", "holds animations; a hand model file holds one rest pose");
  }

 private:
  [[noreturn]] void Fail(const std::string& where, const std::string& what) const {
    ThrowFileError(path_, "glTF " + (where.empty() ? "" : where + " ") + what);
  }

  const Json& Required(const Json& object, const std::string& key, const std::string& at) const {
    if (!object.is_object() || !object.contains(key)) Fail(at, "has no " + key);
    return object[key];
  }

  // The length of a top-level array (0 when absent).
  std::size_t Count(const std::string& key) const {
    if (!root_.contains(key)) return 0;
    if (!root_[key].is_array()) Fail(key, "is not an array");
    return root_[key].size();
  }

  template <typename F>
  void ForEach(const std::string& key, F&& check) const {
    if (!root_.contains(key)) return;
    for (std::size_t i = 0; i < root_[key].size(); ++i) {
      const std::string at = key + "[" + std::to_string(i) + "]";
      if (!root_[key][i].is_object()) Fail(at, "is not an object");
      check(root_[key][i], at);
    }
  }

  std::int64_t Integer(const Json& object, const std::string& key, const std::string& at, std::int64_t low, bool required,
                       std::int64_t high = std::int64_t{1} << 40) const {
    if (!object.contains(key)) {
      if (required) Fail(at, "has no " + key);
      return 0;
    }
    const Json& value = object[key];
    if (!value.is_number_integer() || value.get<std::int64_t>() < low || value.get<std::int64_t>() > high) {
      Fail(at, key + " must be an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
    }
    return value.get<std::int64_t>();
  }

  std::size_t Index(const Json& object, const std::string& key, std::size_t count, const std::string& at, bool required) const {
    if (!object.is_object()) Fail(at, "is not an object");
    if (!object.contains(key)) {
      if (required) Fail(at, "has no " + key);
      return 0;
    }
    const Json& value = object[key];
    if (!value.is_number_unsigned() || value.get<std::uint64_t>() >= count) {
      Fail(at, key + " must index one of " + std::to_string(count));
    }
    return static_cast<std::size_t>(value.get<std::uint64_t>());
  }

  void IndexArray(const Json& array, std::size_t count, const std::string& at, bool non_empty) const {
    if (!array.is_array() || (non_empty && array.empty())) Fail(at, non_empty ? "must be a non-empty array" : "must be an array");
    for (const Json& value : array) {
      if (!value.is_number_unsigned() || value.get<std::uint64_t>() >= count) Fail(at, "must index one of " + std::to_string(count));
    }
  }

  const Json& root_;
  const std::filesystem::path& path_;
};

// The JSON chunk of a binary glTF: a 12-byte header (magic, version 2, length), then chunks of
// (length, type, data), the first of type JSON.
std::string GlbJson(const std::vector<std::uint8_t>& bytes, const std::filesystem::path& path) {
  const auto word = [&](std::size_t at) {
    std::uint32_t value;
    std::memcpy(&value, bytes.data() + at, 4);
    return value;
  };
  if (bytes.size() < 20 || std::memcmp(bytes.data(), "glTF", 4) != 0) ThrowFileError(path, "not a binary glTF file");
  if (word(4) != 2) ThrowFileError(path, "binary glTF version " + std::to_string(word(4)) + ", not 2");
  if (word(8) > bytes.size()) ThrowFileError(path, "truncated: its header declares " + std::to_string(word(8)) + " bytes");
  const std::uint32_t json_bytes = word(12);
  if (word(16) != 0x4E4F534Au || json_bytes > bytes.size() - 20) ThrowFileError(path, "binary glTF without a whole JSON chunk");
  return std::string(reinterpret_cast<const char*>(bytes.data()) + 20, json_bytes);
}

}  // namespace

void CheckGltfStructure(const std::filesystem::path& path) {
  const std::string extension = path.extension().string();
  const bool binary = extension == ".glb" || extension == ".GLB";
  if (!binary && extension != ".gltf" && extension != ".GLTF") return;
  const std::string text = binary ? GlbJson(ReadFileBytes(path), path) : ReadFileText(path);
  Json root;
  try {
    root = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    ThrowFileError(path, std::string("glTF is not valid JSON: ") + JsonErrorText(e));
  }
  try {
    GltfChecker(root, path).Check();
  } catch (const nlohmann::json::exception& e) {
    ThrowFileError(path, std::string("glTF is malformed: ") + JsonErrorText(e));
  }
}

}  // namespace handpose
