#include "handpose/model/load_skinned_mesh.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <array>
#include <map>
#include <unordered_map>

#include "handpose/core/error.h"
#include "handpose/model/check_gltf_structure.h"

namespace handpose {
namespace {

// Largest difference between the bind-shape estimates of two bones that still counts as "the rest
// pose is the bind pose" (model units; float precision of the files).
constexpr double kBindTolerance = 1e-4;

Eigen::Affine3d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d matrix;
  matrix << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return Eigen::Affine3d(matrix);
}

Eigen::Affine3d ScaleTranslation(Eigen::Affine3d transform, double scale) {
  transform.translation() *= scale;
  return transform;
}

// Transform of node relative to the scene's root node (the root's own transform is assimp's
// up-axis correction, which handpose does not apply).
Eigen::Affine3d SceneTransform(const aiNode* node) {
  Eigen::Affine3d transform = Eigen::Affine3d::Identity();
  for (const aiNode* n = node; n != nullptr && n->mParent != nullptr; n = n->mParent) {
    transform = ToEigen(n->mTransformation) * transform;
  }
  return transform;
}

bool HasBoneBelow(const aiNode* node, const std::map<std::string, const aiBone*>& bones) {
  if (bones.count(node->mName.C_Str())) return true;
  for (unsigned i = 0; i < node->mNumChildren; ++i) {
    if (HasBoneBelow(node->mChildren[i], bones)) return true;
  }
  return false;
}

// Collects the skeleton's nodes parents first: every bone, plus the non-bone nodes between bones
// (COLLADA's `root` joint above the weighted bones). Nodes above the first node that holds bones in
// more than one branch, or that is a bone, stay out, unless the file names a skeleton root.
void CollectJointNodes(const aiNode* node, const std::map<std::string, const aiBone*>& bones,
                       const std::string& skeleton_root, bool inside, std::vector<const aiNode*>& out) {
  if (!HasBoneBelow(node, bones)) return;
  const bool is_bone = bones.count(node->mName.C_Str()) > 0;
  const bool is_root = !skeleton_root.empty() && skeleton_root == node->mName.C_Str();
  const bool include = inside || is_bone || is_root;
  if (include) out.push_back(node);
  for (unsigned i = 0; i < node->mNumChildren; ++i) CollectJointNodes(node->mChildren[i], bones, skeleton_root, include, out);
}

// COLLADA names the root of a controller's skeleton in <instance_controller><skeleton>#name; assimp
// does not keep it, so it is looked up in the file text.
std::string ColladaSkeletonRoot(const std::filesystem::path& path) {
  if (path.extension() != ".dae") return {};
  std::ifstream in(path);
  std::string line;
  const std::string open = "<skeleton>#";
  while (std::getline(in, line)) {
    const std::size_t start = line.find(open);
    if (start == std::string::npos) continue;
    const std::size_t begin = start + open.size();
    const std::size_t end = line.find('<', begin);
    return line.substr(begin, end - begin);
  }
  return {};
}

struct VertexKey {
  float position[3];
  bool operator==(const VertexKey& other) const { return std::memcmp(position, other.position, sizeof(position)) == 0; }
};
struct VertexKeyHash {
  std::size_t operator()(const VertexKey& key) const {
    std::uint32_t bits[3];
    std::memcpy(bits, key.position, sizeof(bits));
    return (std::size_t{bits[0]} * 73856093u) ^ (std::size_t{bits[1]} * 19349663u) ^ (std::size_t{bits[2]} * 83492791u);
  }
};

}  // namespace

void MeshImportOptions::Check() const {
  CheckInput(std::isfinite(millimetres_per_unit) && millimetres_per_unit >= 0, "MeshImportOptions",
             "millimetres_per_unit must be >= 0 (0 = from the file)");
}

ImportedSkinnedMesh LoadSkinnedMesh(const std::filesystem::path& path, const MeshImportOptions& options) {
  options.Check();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) ThrowFileError(path, "no such file");
  CheckGltfStructure(path);
  Assimp::Importer importer;
  // Keep the file's own vertices and node graph; handpose merges and triangulates itself.
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    ThrowFileError(path, std::string("cannot import: ") + importer.GetErrorString());
  }
  const aiMesh* mesh = nullptr;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    if (scene->mMeshes[i]->mNumBones == 0) continue;
    if (mesh != nullptr) ThrowFileError(path, "holds more than one skinned mesh; handpose expects one hand");
    mesh = scene->mMeshes[i];
  }
  if (mesh == nullptr) ThrowFileError(path, "holds no skinned mesh (no mesh with bones)");
  if (mesh->mNumVertices == 0 || mesh->mNumFaces == 0) ThrowFileError(path, "the skinned mesh is empty");

  ImportedSkinnedMesh result;
  result.millimetres_per_unit = options.millimetres_per_unit > 0 ? options.millimetres_per_unit : 1000.0;
  const double unit = result.millimetres_per_unit;

  // Skeleton: bones and the joints between them, parents first.
  std::map<std::string, const aiBone*> bones;
  for (unsigned b = 0; b < mesh->mNumBones; ++b) bones[mesh->mBones[b]->mName.C_Str()] = mesh->mBones[b];
  std::vector<const aiNode*> nodes;
  CollectJointNodes(scene->mRootNode, bones, ColladaSkeletonRoot(path), false, nodes);
  for (const auto& entry : bones) {
    const std::string& name = entry.first;
    if (std::none_of(nodes.begin(), nodes.end(), [&](const aiNode* n) { return name == n->mName.C_Str(); })) {
      ThrowFileError(path, "bone '" + name + "' has no node in the scene");
    }
  }

  // The bind shape: for every bone, scene(bone) * offset(bone) maps raw mesh space to the rest pose.
  // They agree when the file's rest pose is its bind pose; that common matrix is the bind shape.
  Eigen::Affine3d bind_shape = Eigen::Affine3d::Identity();
  bool have_bind_shape = false;
  for (const aiNode* node : nodes) {
    const auto bone = bones.find(node->mName.C_Str());
    if (bone == bones.end() || bone->second->mNumWeights == 0) continue;
    const Eigen::Affine3d estimate = SceneTransform(node) * ToEigen(bone->second->mOffsetMatrix);
    if (!have_bind_shape) {
      bind_shape = estimate;
      have_bind_shape = true;
    } else if ((estimate.matrix() - bind_shape.matrix()).cwiseAbs().maxCoeff() > kBindTolerance) {
      ThrowFileError(path, "the scene's rest pose differs from the bind pose at bone '" + bone->first +
                               "'; handpose needs a file exported in its bind pose");
    }
  }
  result.source_to_model = ScaleTranslation(bind_shape, unit);

  std::vector<Joint> joints;
  std::unordered_map<const aiNode*, int> joint_index;
  for (const aiNode* node : nodes) {
    Joint joint;
    joint.name = node->mName.C_Str();
    const auto parent = joint_index.find(node->mParent);
    joint.parent = parent == joint_index.end() ? -1 : parent->second;
    joint.rest_local = ScaleTranslation(joint.parent < 0 ? SceneTransform(node) : ToEigen(node->mTransformation), unit);
    const Eigen::Affine3d scene_from_joint = ScaleTranslation(SceneTransform(node), unit);
    joint.inverse_bind = scene_from_joint.inverse();  // rest pose = bind pose, in the model frame
    const auto bone = bones.find(joint.name);
    joint.skinned = bone != bones.end() && bone->second->mNumWeights > 0;
    joint_index[node] = static_cast<int>(joints.size());
    joints.push_back(joint);
  }
  result.skinned.skeleton = Skeleton(std::move(joints));

  // Influences of the file's vertices.
  std::vector<std::vector<BoneInfluence>> file_influences(mesh->mNumVertices);
  for (unsigned b = 0; b < mesh->mNumBones; ++b) {
    const aiBone* bone = mesh->mBones[b];
    const int joint = result.skinned.skeleton.Find(bone->mName.C_Str());
    for (unsigned w = 0; w < bone->mNumWeights; ++w) {
      const aiVertexWeight& weight = bone->mWeights[w];
      if (weight.mVertexId >= mesh->mNumVertices) ThrowFileError(path, "a bone weight names a vertex that does not exist");
      if (weight.mWeight > 0) file_influences[weight.mVertexId].push_back({joint, weight.mWeight});
    }
  }
  for (auto& vertex : file_influences) {
    std::stable_sort(vertex.begin(), vertex.end(), [](const BoneInfluence& a, const BoneInfluence& b) { return a.weight > b.weight; });
  }

  // Merge the file's vertices by position (raw space) and build the OpenMesh mesh in the model frame.
  std::unordered_map<VertexKey, int, VertexKeyHash> merged_index;
  std::vector<int> file_to_merged(mesh->mNumVertices);
  TriangleMesh& out = result.skinned.mesh;
  out.request_vertex_normals();
  out.request_face_normals();
  unsigned corner_count = 0;
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) corner_count += mesh->mFaces[f].mNumIndices;
  const bool merge_by_position = corner_count == mesh->mNumVertices;
  for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
    const aiVector3D& p = mesh->mVertices[v];
    // Without merging, every vertex gets a key of its own (its index in the first coordinate's place).
    const VertexKey key = merge_by_position ? VertexKey{{p.x, p.y, p.z}} : VertexKey{{static_cast<float>(v), 0, 0}};
    const auto [it, inserted] = merged_index.emplace(key, static_cast<int>(out.n_vertices()));
    if (inserted) {
      const Eigen::Vector3d scaled = (bind_shape.linear() * Eigen::Vector3d(p.x, p.y, p.z) + bind_shape.translation()) * unit;
      out.add_vertex(TriangleMesh::Point(static_cast<float>(scaled.x()), static_cast<float>(scaled.y()),
                                         static_cast<float>(scaled.z())));
      result.skinned.influences.push_back(file_influences[v]);
    }
    file_to_merged[v] = it->second;
  }
  result.source_vertex_count = static_cast<int>(out.n_vertices());
  std::vector<std::array<int, 3>> triangles;
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    const aiFace& face = mesh->mFaces[f];
    if (face.mNumIndices < 3) continue;
    for (unsigned k = 1; k + 1 < face.mNumIndices; ++k) {
      std::array<int, 3> corners = {file_to_merged[face.mIndices[0]], file_to_merged[face.mIndices[k]],
                                    file_to_merged[face.mIndices[k + 1]]};
      if (corners[0] == corners[1] || corners[1] == corners[2] || corners[0] == corners[2]) {
        ++result.degenerate_triangles;
        continue;
      }
      triangles.push_back(corners);
    }
    ++result.skinned.source_face_count;
  }
  // Triangles face outwards (counter-clockwise seen from outside), whatever the file did: LibHand's
  // right hands, mirrored copies of the left, come inside out. A closed surface encloses a positive
  // signed volume when it faces outwards.
  double signed_volume = 0;
  for (const std::array<int, 3>& t : triangles) {
    const auto& a = out.point(TriangleMesh::VertexHandle(t[0]));
    const auto& b = out.point(TriangleMesh::VertexHandle(t[1]));
    const auto& c = out.point(TriangleMesh::VertexHandle(t[2]));
    signed_volume += static_cast<double>(a | (b % c));
  }
  if (signed_volume < 0) {
    for (std::array<int, 3>& t : triangles) std::swap(t[1], t[2]);
  }
  result.detached_triangles = AddTrianglesDetachingNonManifold(result.skinned, triangles);
  out.update_normals();
  result.skinned.Check(path.string());
  return result;
}

}  // namespace handpose
