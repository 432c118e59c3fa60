// A linear-blend-skinned triangle mesh: rest geometry held in OpenMesh (positions, triangles, vertex
// normals), a skeleton, and each vertex's bone influences. Units are millimetres (importers convert).
// Influences are kept exactly as the source has them (LibHand has up to 9 a vertex); GPU paths that
// take a fixed 4 ask for LimitInfluences.
#pragma once

#include <array>
#include <vector>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "handpose/model/skeleton.h"

namespace handpose {

using TriangleMesh = OpenMesh::TriMesh_ArrayKernelT<>;

struct BoneInfluence {
  int joint = 0;
  float weight = 0;
};

struct SkinnedMesh {
  TriangleMesh mesh;
  Skeleton skeleton;
  // influences[v]: the joints vertex v follows, weights summing to 1, strongest first.
  std::vector<std::vector<BoneInfluence>> influences;
  // Faces as the source file counts them (a quad counts once), for reports.
  int source_face_count = 0;

  int vertex_count() const { return static_cast<int>(mesh.n_vertices()); }
  int triangle_count() const { return static_cast<int>(mesh.n_faces()); }
  int MaxInfluences() const;

  // Throws Error(context: ...) unless the mesh is non-empty, every vertex has influences on existing
  // joints with weights summing to 1 (within 1e-3) and every position is finite.
  void Check(const std::string& context) const;
};

// The rest positions as a 3 x V matrix (float, mm).
Eigen::Matrix3Xf RestPositions(const SkinnedMesh& mesh);
// Triangles as a 3 x F matrix of vertex indices.
Eigen::Matrix3Xi Triangles(const SkinnedMesh& mesh);

// Adds triangles (vertex indices) to mesh.mesh. Real meshes have a few triangles OpenMesh cannot
// attach (LibHand: 7, at spots where the surface touches itself); such a triangle gets its own copies
// of its vertices, as OpenMesh's own file readers do. The copies keep position and influences, so
// skinning and rendering are unchanged. Returns the number of triangles detached that way.
int AddTrianglesDetachingNonManifold(SkinnedMesh& mesh, const std::vector<std::array<int, 3>>& triangles);

// Keeps at most max_influences per vertex (the strongest), renormalised to sum 1.
SkinnedMesh LimitInfluences(const SkinnedMesh& mesh, int max_influences);

}  // namespace handpose
