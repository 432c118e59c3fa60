// Linear blend skinning on the CPU: v' = sum_i w_i M_{j_i} v, with M_j = G_j * inverse_bind_j the
// skinning matrix of joint j (G_j its posed mesh-from-joint transform). The influences are packed
// once into flat arrays so that skinning a pose allocates nothing and streams through memory.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "handpose/model/hand_rig.h"
#include "handpose/model/skinned_mesh.h"

namespace handpose {

// Homogeneous 4x4 (last row 0 0 0 1): a 4x4 float matrix times a 4-vector is four SIMD multiply-adds,
// which measured 3x faster than blending 3x4 matrices (docs/results.md, "Hand model").
using SkinningMatrix = Eigen::Matrix4f;

// M_j = global[j] * inverse_bind_j for every joint.
void ComputeSkinningMatrices(const Skeleton& skeleton, const std::vector<Eigen::Affine3d>& global,
                             std::vector<SkinningMatrix>& skinning);

// The same from the rig's transforms (hand_rig.h): skinning[j] = global[j] * inverse_bind_j.
void ComputeSkinningMatrices(const Skeleton& skeleton, const std::vector<RigidTransform<double>>& global,
                             std::vector<SkinningMatrix>& skinning);

class LinearBlendSkinning {
 public:
  explicit LinearBlendSkinning(const SkinnedMesh& mesh);

  int vertex_count() const { return static_cast<int>(rest_.cols()); }
  Eigen::Matrix3Xf rest_positions() const { return rest_.topRows<3>(); }

  // Posed positions (3 x V, resized only if needed). skinning has one matrix per joint.
  void Skin(const std::vector<SkinningMatrix>& skinning, Eigen::Matrix3Xf& positions) const;

 private:
  Eigen::Matrix4Xf rest_;  // homogeneous (w = 1)
  std::vector<int> offsets_;  // influences of vertex v are [offsets_[v], offsets_[v + 1])
  std::vector<int> joints_;
  std::vector<float> weights_;
};

}  // namespace handpose
