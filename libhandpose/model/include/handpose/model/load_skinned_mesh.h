// Imports a skinned mesh from COLLADA (.dae) or glTF 2.0 (.glb/.gltf) through assimp.
//
// What the importer guarantees, whatever the file:
//  - the model frame is the file's scene frame (assimp's up-axis correction is not applied) in
//    millimetres;
//  - when the importer gives every face corner its own vertex (COLLADA), vertices are merged by
//    position (LibHand: 10,144 corners -> 1,722 positions); files with shared vertices (glTF) keep
//    theirs; polygons are fan-triangulated;
//  - non-manifold spots are repaired rather than refused, and counted (see ImportedSkinnedMesh);
//  - the rest pose is the bind pose: skinning with the rest transforms reproduces the rest positions
//    exactly. The bind-shape matrix (COLLADA) is folded into the rest positions and kept as
//    source_to_model, so that offsets given in the file's raw mesh space (such as NYU's keypoint
//    offsets) can be mapped into the model frame.
#pragma once

#include <filesystem>

#include "handpose/model/skinned_mesh.h"

namespace handpose {

struct MeshImportOptions {
  // Millimetres per model unit. 0: from the file (COLLADA <unit meter>, glTF metres), i.e. 1000 for
  // both sample files; LibHand's model needs 58 (its palm is 0.61 units wide, 35.3 mm in NYU labels).
  double millimetres_per_unit = 0;

  void Check() const;
};

struct ImportedSkinnedMesh {
  SkinnedMesh skinned;
  // Maps a point of the file's raw mesh space (before the bind-shape matrix, scaled to mm) to the model
  // frame. For LibHand's right hand this includes a mirror in y.
  Eigen::Affine3d source_to_model = Eigen::Affine3d::Identity();
  double millimetres_per_unit = 1000;
  // Distinct vertex positions of the source (the mesh may hold a few more, see detached_triangles).
  int source_vertex_count = 0;
  // Repairs made while building the OpenMesh mesh: triangles that needed their own vertex copies
  // (non-manifold spots), and triangles dropped because two corners are the same vertex.
  int detached_triangles = 0;
  int degenerate_triangles = 0;
};

// Throws Error naming the file for a missing or unreadable file, a scene without a skinned mesh,
// several skinned meshes, weights that do not sum to 1 or a mesh that is not a manifold.
ImportedSkinnedMesh LoadSkinnedMesh(const std::filesystem::path& path, const MeshImportOptions& options = {});

}  // namespace handpose
