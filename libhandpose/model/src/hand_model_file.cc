#include "handpose/model/hand_model_file.h"

#include "handpose/core/binary_file.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

constexpr const char* kKind = "hand-model";
// Bounds that no real hand model reaches; a larger count in a file means damage.
constexpr std::uint64_t kMaxCount = 10'000'000;

void WriteAffine(BinaryWriter& writer, const Eigen::Affine3d& transform) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) writer.Write<double>(transform.matrix()(r, c));
  }
}

Eigen::Affine3d ReadAffine(BinaryReader& reader, const std::string& field) {
  Eigen::Affine3d transform = Eigen::Affine3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) transform.matrix()(r, c) = reader.Read<double>(field);
  }
  return transform;
}

std::uint64_t ReadCount(BinaryReader& reader, const std::string& field, const std::filesystem::path& path) {
  const auto count = reader.Read<std::uint64_t>(field);
  if (count > kMaxCount) ThrowFileError(path, "'" + field + "' of " + std::to_string(count) + " is not plausible");
  return count;
}

}  // namespace

void WriteHandModelFile(const std::filesystem::path& path, const HandModel& model) {
  CheckInput(model.side() == HandSide::kRight, path.string(),
             "a hand model file holds a right hand; a left hand is its mirror image (MirrorHandModel)");
  const SkinnedMesh& mesh = model.mesh();
  BinaryWriter writer;
  writer.Write<std::uint64_t>(static_cast<std::uint64_t>(mesh.skeleton.size()));
  for (const Joint& joint : mesh.skeleton.joints()) {
    writer.WriteString(joint.name);
    writer.Write<std::int32_t>(joint.parent);
    WriteAffine(writer, joint.rest_local);
    WriteAffine(writer, joint.inverse_bind);
    writer.Write<std::uint8_t>(joint.skinned ? 1 : 0);
  }
  writer.Write<std::uint64_t>(static_cast<std::uint64_t>(mesh.vertex_count()));
  for (const auto vertex : mesh.mesh.vertices()) {
    const auto& p = mesh.mesh.point(vertex);
    for (int c = 0; c < 3; ++c) writer.Write<float>(p[c]);
    const auto& influences = mesh.influences[static_cast<std::size_t>(vertex.idx())];
    writer.Write<std::uint8_t>(static_cast<std::uint8_t>(influences.size()));
    for (const BoneInfluence& influence : influences) {
      writer.Write<std::int32_t>(influence.joint);
      writer.Write<float>(influence.weight);
    }
  }
  const Eigen::Matrix3Xi triangles = Triangles(mesh);
  writer.Write<std::uint64_t>(static_cast<std::uint64_t>(triangles.cols()));
  for (Eigen::Index t = 0; t < triangles.cols(); ++t) {
    for (int c = 0; c < 3; ++c) writer.Write<std::int32_t>(triangles(c, t));
  }
  writer.Write<std::int32_t>(mesh.source_face_count);
  writer.Write<std::uint64_t>(model.keypoints().size());
  for (const Keypoint& keypoint : model.keypoints()) {
    writer.WriteString(keypoint.name);
    writer.WriteString(keypoint.group);
    writer.Write<std::int32_t>(keypoint.joint);
    for (int c = 0; c < 3; ++c) writer.Write<double>(keypoint.local[c]);
    writer.Write<double>(keypoint.radius_mm);
  }
  const nlohmann::json metadata = {{"units", "mm"},
                                   {"vertices", mesh.vertex_count()},
                                   {"triangles", mesh.triangle_count()},
                                   {"joints", mesh.skeleton.size()},
                                   {"keypoints", model.keypoints().size()},
                                   {"source_vertex_count", model.source().source_vertex_count}};
  WriteVersionedFile(path, {kKind, kHandModelFileVersion, metadata, writer.TakeBytes()});
}

HandModel ReadHandModelFile(const std::filesystem::path& path) {
  const VersionedFile file = ReadVersionedFile(path, kKind, kHandModelFileVersion);
  BinaryReader reader(file.payload, path.string());
  SkinnedMesh mesh;
  std::vector<Joint> joints(ReadCount(reader, "joint count", path));
  for (Joint& joint : joints) {
    joint.name = reader.ReadString("joint name");
    joint.parent = reader.Read<std::int32_t>("joint parent");
    joint.rest_local = ReadAffine(reader, "joint rest transform");
    joint.inverse_bind = ReadAffine(reader, "joint inverse bind");
    joint.skinned = reader.Read<std::uint8_t>("joint skinned") != 0;
  }
  try {
    mesh.skeleton = Skeleton(std::move(joints));
  } catch (const Error& e) {
    ThrowFileError(path, e.what());
  }
  const std::uint64_t vertices = ReadCount(reader, "vertex count", path);
  mesh.influences.resize(vertices);
  for (std::uint64_t v = 0; v < vertices; ++v) {
    float p[3];
    for (float& c : p) c = reader.Read<float>("vertex position");
    mesh.mesh.add_vertex(TriangleMesh::Point(p[0], p[1], p[2]));
    const int count = reader.Read<std::uint8_t>("influence count");
    for (int i = 0; i < count; ++i) {
      const int joint = reader.Read<std::int32_t>("influence joint");
      const float weight = reader.Read<float>("influence weight");
      mesh.influences[v].push_back({joint, weight});
    }
  }
  const std::uint64_t triangles = ReadCount(reader, "triangle count", path);
  for (std::uint64_t t = 0; t < triangles; ++t) {
    int corner[3];
    for (int& c : corner) {
      c = reader.Read<std::int32_t>("triangle");
      if (c < 0 || static_cast<std::uint64_t>(c) >= vertices) ThrowFileError(path, "a triangle names a vertex that does not exist");
    }
    if (!mesh.mesh.add_face(TriangleMesh::VertexHandle(corner[0]), TriangleMesh::VertexHandle(corner[1]),
                            TriangleMesh::VertexHandle(corner[2])).is_valid()) {
      ThrowFileError(path, "triangle " + std::to_string(t) + " makes the mesh non-manifold");
    }
  }
  mesh.source_face_count = reader.Read<std::int32_t>("source face count");
  std::vector<Keypoint> keypoints(ReadCount(reader, "keypoint count", path));
  for (Keypoint& keypoint : keypoints) {
    keypoint.name = reader.ReadString("keypoint name");
    keypoint.group = reader.ReadString("keypoint group");
    keypoint.joint = reader.Read<std::int32_t>("keypoint joint");
    for (int c = 0; c < 3; ++c) keypoint.local[c] = reader.Read<double>("keypoint offset");
    keypoint.radius_mm = reader.Read<double>("keypoint radius");
  }
  reader.ExpectEnd();
  mesh.mesh.request_vertex_normals();
  mesh.mesh.request_face_normals();
  mesh.mesh.update_normals();
  HandModelSource source;
  source.source_vertex_count = file.metadata.value("source_vertex_count", static_cast<int>(vertices));
  source.millimetres_per_unit = 1;
  try {
    return HandModel(std::move(mesh), std::move(keypoints), source);
  } catch (const Error& e) {
    ThrowFileError(path, e.what());
  }
}

}  // namespace handpose
