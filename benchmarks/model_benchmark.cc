// Speed of posing the hand model: linear blend skinning of the whole mesh, and forward kinematics
// with the 36 keypoints (what IK evaluates per particle). The peer for skinning is the textbook
// loop (transform the vertex by each influencing bone, blend the points), measured in the same run.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "handpose/model/hand_model.h"

namespace handpose {
namespace {

const HandModel& Model(int which) {
  static const HandModel default_hand = LoadHandModel(DefaultHandModelPath());
  static const HandModel* libhand = [] {
    const std::filesystem::path path =
        std::filesystem::path(HANDPOSE_SHARED_DATA_DIR) / "libhand/hand_palm_parent_medium_wrist_dec_0.05_right.dae";
    return std::filesystem::exists(path) ? new HandModel(LoadHandModel(path)) : nullptr;
  }();
  return which == 1 && libhand != nullptr ? *libhand : default_hand;
}

PoseCoefficients SomePose() {
  PoseCoefficients pose = PoseCoefficients::Zero();
  pose.segment<3>(coeff::kPositionX) << 10, -20, 600;
  pose.segment<3>(coeff::kOrientationX) << 0.3, 0.2, -0.1;
  for (int f = 0; f < coeff::kFingerCount; ++f) pose[coeff::FingerKnuckleMid(f)] = -0.8;
  pose[coeff::kThumbK1Phi] = -0.4;
  return pose;
}

void BM_PoseMesh(benchmark::State& state) {
  const HandModel& model = Model(static_cast<int>(state.range(0)));
  const PoseCoefficients pose = SomePose();
  Eigen::Matrix3Xf positions;
  HandModel::PoseWorkspace workspace;
  for (auto _ : state) {
    model.PoseMesh(pose, 1.0, positions, workspace);
    benchmark::DoNotOptimize(positions.data());
  }
  state.SetLabel(std::to_string(model.mesh().vertex_count()) + " vertices");
}
BENCHMARK(BM_PoseMesh)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The peer: per vertex, per influence, transform then blend (no packing, no matrix blending).
void BM_PoseMeshTextbook(benchmark::State& state) {
  const HandModel& model = Model(static_cast<int>(state.range(0)));
  const SkinnedMesh& mesh = model.mesh();
  const PoseCoefficients pose = SomePose();
  const Eigen::Matrix3Xf rest = RestPositions(mesh);
  Eigen::Matrix3Xf positions(3, rest.cols());
  std::vector<RigidTransform<double>> joints;
  for (auto _ : state) {
    model.rig().Pose(pose.data(), 1.0, joints);
    std::vector<Eigen::Affine3f> skinning(joints.size());
    for (std::size_t j = 0; j < joints.size(); ++j) {
      Eigen::Affine3d global = Eigen::Affine3d::Identity();
      global.linear() = joints[j].linear;
      global.translation() = joints[j].translation;
      skinning[j] = (global * mesh.skeleton.joint(static_cast<int>(j)).inverse_bind).cast<float>();
    }
    for (Eigen::Index v = 0; v < rest.cols(); ++v) {
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      for (const BoneInfluence& influence : mesh.influences[static_cast<std::size_t>(v)]) {
        sum += influence.weight * (skinning[static_cast<std::size_t>(influence.joint)] * Eigen::Vector3f(rest.col(v)));
      }
      positions.col(v) = sum;
    }
    benchmark::DoNotOptimize(positions.data());
  }
  state.SetLabel(std::to_string(mesh.vertex_count()) + " vertices");
}
BENCHMARK(BM_PoseMeshTextbook)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_SkinOnly(benchmark::State& state) {
  const HandModel& model = Model(static_cast<int>(state.range(0)));
  const LinearBlendSkinning skinning(model.mesh());
  std::vector<Eigen::Affine3d> rest;
  model.mesh().skeleton.ForwardKinematics(model.mesh().skeleton.RestLocalTransforms(), Eigen::Affine3d::Identity(), rest);
  std::vector<SkinningMatrix> matrices;
  ComputeSkinningMatrices(model.mesh().skeleton, rest, matrices);
  Eigen::Matrix3Xf positions;
  for (auto _ : state) {
    skinning.Skin(matrices, positions);
    benchmark::DoNotOptimize(positions.data());
  }
}
BENCHMARK(BM_SkinOnly)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_PoseKeypoints(benchmark::State& state) {
  const HandModel& model = Model(0);
  const PoseCoefficients pose = SomePose();
  std::vector<RigidTransform<double>> joints;
  std::vector<Eigen::Vector3d> positions;
  for (auto _ : state) {
    model.PoseKeypoints(pose.data(), 1.0, joints, positions);
    benchmark::DoNotOptimize(positions.data());
  }
}
BENCHMARK(BM_PoseKeypoints)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace handpose

BENCHMARK_MAIN();
