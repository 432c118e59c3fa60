// Simplifies a skinned mesh to a requested number of triangles with OpenMesh's quadric-error
// decimater (Garland-Heckbert edge collapses onto existing vertices), as Tompson et al. did to bring
// LibHand's 20k-triangle hand to 3,381 faces. Collapses keep one of the two vertices where it was, so
// every surviving vertex keeps its exact skin weights. The geometric error of the result is measured
// as the distance between the two surfaces, both ways (vertices to the other mesh's triangles).
#pragma once

#include "handpose/model/skinned_mesh.h"

namespace handpose {

struct DecimationOptions {
  // Triangles the result should have.
  int target_triangles = 3381;
  // Largest change of a face normal a collapse may cause (degrees); 0 disables the limit. Keeps
  // fingertips and the thin webbing from folding over.
  double max_normal_deviation_degrees = 60;

  void Check() const;
};

struct DecimationReport {
  int triangles_before = 0;
  int triangles_after = 0;
  int vertices_before = 0;
  int vertices_after = 0;
  // Symmetric surface distance between input and result (mm): largest and mean over vertices.
  double max_error_mm = 0;
  double mean_error_mm = 0;
};

SkinnedMesh DecimateSkinnedMesh(const SkinnedMesh& mesh, const DecimationOptions& options, DecimationReport* report = nullptr);

// Distance from each point to the nearest triangle of a mesh (brute force; meshes of a few thousand
// triangles), used for the decimation error.
std::vector<float> PointToMeshDistances(const Eigen::Matrix3Xf& points, const Eigen::Matrix3Xf& vertices,
                                        const Eigen::Matrix3Xi& triangles);

}  // namespace handpose
