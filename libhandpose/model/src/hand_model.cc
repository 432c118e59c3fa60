#include "handpose/model/hand_model.h"

#include <cmath>

#include "handpose/core/error.h"

namespace handpose {

void HandModelOptions::Check() const {
  CheckInput(std::isfinite(millimetres_per_unit) && millimetres_per_unit >= 0, "HandModelOptions",
             "millimetres_per_unit must be >= 0 (0 = automatic)");
}

HandModel::HandModel(ImportedSkinnedMesh mesh, std::vector<KeypointDefinition> keypoints)
    : mesh_(std::move(mesh)), rig_(mesh_.skinned.skeleton), keypoints_(PlaceKeypoints(mesh_, keypoints)),
      skinning_(mesh_.skinned) {}

int HandModel::FindKeypoint(const std::string& name) const {
  for (std::size_t k = 0; k < keypoints_.size(); ++k) {
    if (keypoints_[k].name == name) return static_cast<int>(k);
  }
  return -1;
}

std::vector<Eigen::Vector3d> HandModel::KeypointPositions(const PoseCoefficients& coefficients, double scale) const {
  std::vector<RigidTransform<double>> joints;
  std::vector<Eigen::Vector3d> positions;
  PoseKeypoints(coefficients.data(), scale, joints, positions);
  return positions;
}

void HandModel::PoseMesh(const PoseCoefficients& coefficients, double scale, Eigen::Matrix3Xf& positions) const {
  std::vector<RigidTransform<double>> joints;
  rig_.Pose(coefficients.data(), scale, joints);
  std::vector<SkinningMatrix> skinning(joints.size());
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = mesh_.skinned.skeleton.joint(static_cast<int>(j));
    Eigen::Matrix<double, 3, 4> m;
    m.leftCols<3>() = joints[j].linear * joint.inverse_bind.linear();
    m.col(3) = joints[j].linear * joint.inverse_bind.translation() + joints[j].translation;
    skinning[j] = m.cast<float>();
  }
  skinning_.Skin(skinning, positions);
}

double HandModel::InterpenetrationPenalty(const PoseCoefficients& coefficients, double scale) const {
  return SphereOverlapPenalty(keypoints_, KeypointPositions(coefficients, scale), scale);
}

HandModel LoadHandModel(const std::filesystem::path& path, const HandModelOptions& options) {
  options.Check();
  MeshImportOptions import;
  import.millimetres_per_unit = options.millimetres_per_unit;
  if (import.millimetres_per_unit == 0) {
    // Probe the skeleton: a LibHand rig is in LibHand units.
    const ImportedSkinnedMesh probe = LoadSkinnedMesh(path);
    const bool libhand = probe.skinned.skeleton.Find("finger5joint1") >= 0 && probe.skinned.skeleton.Find("metacarpals") >= 0;
    if (!libhand) return HandModel(probe, NyuKeypointDefinitions());
    import.millimetres_per_unit = kLibHandMillimetresPerUnit;
  }
  try {
    return HandModel(LoadSkinnedMesh(path, import), NyuKeypointDefinitions());
  } catch (const Error& e) {
    const std::string message = e.what();
    if (message.rfind(path.string(), 0) == 0) throw;
    ThrowFileError(path, message);
  }
}

}  // namespace handpose
