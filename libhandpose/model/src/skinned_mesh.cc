#include "handpose/model/skinned_mesh.h"

#include <algorithm>
#include <cmath>

#include <OpenMesh/Core/System/omstream.hh>

#include "handpose/core/error.h"

namespace handpose {

int SkinnedMesh::MaxInfluences() const {
  std::size_t most = 0;
  for (const auto& vertex : influences) most = std::max(most, vertex.size());
  return static_cast<int>(most);
}

void SkinnedMesh::Check(const std::string& context) const {
  CheckInput(mesh.n_vertices() > 0 && mesh.n_faces() > 0, context, "the mesh is empty");
  CheckInput(influences.size() == mesh.n_vertices(), context, "every vertex needs its bone influences");
  CheckInput(skeleton.size() > 0, context, "the mesh has no skeleton");
  for (std::size_t v = 0; v < influences.size(); ++v) {
    const auto& point = mesh.point(TriangleMesh::VertexHandle(static_cast<int>(v)));
    CheckInput(std::isfinite(point[0]) && std::isfinite(point[1]) && std::isfinite(point[2]), context,
               "vertex " + std::to_string(v) + " has a non-finite position");
    CheckInput(!influences[v].empty(), context, "vertex " + std::to_string(v) + " is bound to no bone");
    double sum = 0;
    for (const BoneInfluence& influence : influences[v]) {
      CheckInput(influence.joint >= 0 && influence.joint < skeleton.size(), context,
                 "vertex " + std::to_string(v) + " is bound to a joint that does not exist");
      CheckInput(std::isfinite(influence.weight) && influence.weight >= 0, context,
                 "vertex " + std::to_string(v) + " has a negative or non-finite weight");
      sum += influence.weight;
    }
    CheckInput(std::abs(sum - 1.0) < 1e-3, context,
               "the weights of vertex " + std::to_string(v) + " sum to " + std::to_string(sum) + ", not 1");
  }
}

Eigen::Matrix3Xf RestPositions(const SkinnedMesh& mesh) {
  Eigen::Matrix3Xf positions(3, mesh.vertex_count());
  for (const auto vertex : mesh.mesh.vertices()) {
    const auto& p = mesh.mesh.point(vertex);
    positions.col(vertex.idx()) << p[0], p[1], p[2];
  }
  return positions;
}

Eigen::Matrix3Xi Triangles(const SkinnedMesh& mesh) {
  Eigen::Matrix3Xi triangles(3, mesh.triangle_count());
  for (const auto face : mesh.mesh.faces()) {
    int corner = 0;
    for (const auto vertex : mesh.mesh.fv_range(face)) triangles(corner++, face.idx()) = vertex.idx();
  }
  return triangles;
}

namespace {

// OpenMesh reports rejected faces on its error stream; handpose counts them instead of printing.
class QuietOpenMeshErrors {
 public:
  QuietOpenMeshErrors() : was_enabled_(omerr().is_enabled()) { omerr().disable(); }
  ~QuietOpenMeshErrors() {
    if (was_enabled_) omerr().enable();
  }
  QuietOpenMeshErrors(const QuietOpenMeshErrors&) = delete;
  QuietOpenMeshErrors& operator=(const QuietOpenMeshErrors&) = delete;

 private:
  bool was_enabled_;
};

}  // namespace

int AddTrianglesDetachingNonManifold(SkinnedMesh& mesh, const std::vector<std::array<int, 3>>& triangles) {
  const QuietOpenMeshErrors quiet;
  TriangleMesh& out = mesh.mesh;
  int detached = 0;
  for (const std::array<int, 3>& triangle : triangles) {
    std::array<TriangleMesh::VertexHandle, 3> corners;
    for (int c = 0; c < 3; ++c) {
      CheckInput(triangle[static_cast<std::size_t>(c)] >= 0 && triangle[static_cast<std::size_t>(c)] < static_cast<int>(out.n_vertices()),
                 "mesh", "a triangle names a vertex that does not exist");
      corners[static_cast<std::size_t>(c)] = TriangleMesh::VertexHandle(triangle[static_cast<std::size_t>(c)]);
    }
    if (out.add_face(corners[0], corners[1], corners[2]).is_valid()) continue;
    for (auto& corner : corners) {
      const TriangleMesh::Point point = out.point(corner);
      mesh.influences.push_back(mesh.influences[static_cast<std::size_t>(corner.idx())]);
      corner = out.add_vertex(point);
    }
    out.add_face(corners[0], corners[1], corners[2]);
    ++detached;
  }
  return detached;
}

SkinnedMesh LimitInfluences(const SkinnedMesh& mesh, int max_influences) {
  CheckInput(max_influences >= 1, "LimitInfluences", "max_influences must be at least 1");
  SkinnedMesh limited = mesh;
  for (auto& vertex : limited.influences) {
    std::stable_sort(vertex.begin(), vertex.end(),
                     [](const BoneInfluence& a, const BoneInfluence& b) { return a.weight > b.weight; });
    if (vertex.size() > static_cast<std::size_t>(max_influences)) vertex.resize(static_cast<std::size_t>(max_influences));
    float sum = 0;
    for (const BoneInfluence& influence : vertex) sum += influence.weight;
    for (BoneInfluence& influence : vertex) influence.weight /= sum;
  }
  return limited;
}

}  // namespace handpose
