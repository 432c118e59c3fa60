#include "handpose/model/linear_blend_skinning.h"

namespace handpose {

void ComputeSkinningMatrices(const Skeleton& skeleton, const std::vector<Eigen::Affine3d>& global,
                             std::vector<SkinningMatrix>& skinning) {
  skinning.resize(static_cast<std::size_t>(skeleton.size()));
  for (int j = 0; j < skeleton.size(); ++j) {
    const Eigen::Affine3d m = global[static_cast<std::size_t>(j)] * skeleton.joint(j).inverse_bind;
    skinning[static_cast<std::size_t>(j)] = m.matrix().cast<float>();
  }
}

void ComputeSkinningMatrices(const Skeleton& skeleton, const std::vector<RigidTransform<double>>& global,
                             std::vector<SkinningMatrix>& skinning) {
  skinning.resize(static_cast<std::size_t>(skeleton.size()));
  for (int j = 0; j < skeleton.size(); ++j) {
    const Joint& joint = skeleton.joint(j);
    const RigidTransform<double>& g = global[static_cast<std::size_t>(j)];
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = g.linear * joint.inverse_bind.linear();
    m.topRightCorner<3, 1>() = g.linear * joint.inverse_bind.translation() + g.translation;
    skinning[static_cast<std::size_t>(j)] = m.cast<float>();
  }
}

LinearBlendSkinning::LinearBlendSkinning(const SkinnedMesh& mesh) : rest_(4, mesh.vertex_count()) {
  rest_.topRows<3>() = RestPositions(mesh);
  rest_.row(3).setOnes();
  offsets_.reserve(mesh.influences.size() + 1);
  offsets_.push_back(0);
  for (const auto& vertex : mesh.influences) {
    for (const BoneInfluence& influence : vertex) {
      joints_.push_back(influence.joint);
      weights_.push_back(influence.weight);
    }
    offsets_.push_back(static_cast<int>(joints_.size()));
  }
}

void LinearBlendSkinning::Skin(const std::vector<SkinningMatrix>& skinning, Eigen::Matrix3Xf& positions) const {
  const Eigen::Index count = rest_.cols();
  if (positions.cols() != count) positions.resize(3, count);
  for (Eigen::Index v = 0; v < count; ++v) {
    const Eigen::Vector4f rest = rest_.col(v);
    const int first = offsets_[static_cast<std::size_t>(v)];
    const int last = offsets_[static_cast<std::size_t>(v) + 1];
    // Blend the matrices' columns weighted, then transform once (4 SIMD multiply-adds a column).
    Eigen::Matrix4f blended = weights_[static_cast<std::size_t>(first)] * skinning[static_cast<std::size_t>(joints_[static_cast<std::size_t>(first)])];
    for (int i = first + 1; i < last; ++i) {
      blended.noalias() += weights_[static_cast<std::size_t>(i)] * skinning[static_cast<std::size_t>(joints_[static_cast<std::size_t>(i)])];
    }
    positions.col(v) = (blended * rest).head<3>();
  }
}

}  // namespace handpose
