#include "handpose/model/hand_model.h"

#include <cmath>
#include <cstdlib>

#include "handpose/core/error.h"
#include "handpose/model/hand_model_file.h"

namespace handpose {

void HandModelOptions::Check() const {
  CheckInput(std::isfinite(millimetres_per_unit) && millimetres_per_unit >= 0, "HandModelOptions",
             "millimetres_per_unit must be >= 0 (0 = automatic)");
}

HandModel::HandModel(SkinnedMesh mesh, std::vector<Keypoint> keypoints, HandModelSource source, HandSide side)
    : mesh_(std::move(mesh)), source_(source), rig_(mesh_.skeleton, side), keypoints_(std::move(keypoints)), skinning_(mesh_) {
  mesh_.Check("hand model");
  for (const Keypoint& keypoint : keypoints_) {
    CheckInput(keypoint.joint >= 0 && keypoint.joint < mesh_.skeleton.size(), "hand model",
               "keypoint " + keypoint.name + " is attached to a joint that does not exist");
  }
}

HandModel::HandModel(const ImportedSkinnedMesh& mesh, const std::vector<KeypointDefinition>& keypoints)
    : HandModel(mesh.skinned, PlaceKeypoints(mesh, keypoints),
                {mesh.source_vertex_count, mesh.detached_triangles, mesh.millimetres_per_unit, mesh.source_to_model}) {}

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

void HandModel::PoseMesh(const PoseCoefficients& coefficients, double scale, Eigen::Matrix3Xf& positions,
                         PoseWorkspace& workspace) const {
  rig_.Pose(coefficients.data(), scale, workspace.joints);
  ComputeSkinningMatrices(mesh_.skeleton, workspace.joints, workspace.skinning);
  skinning_.Skin(workspace.skinning, positions);
}

void HandModel::PoseMesh(const PoseCoefficients& coefficients, double scale, Eigen::Matrix3Xf& positions) const {
  PoseWorkspace workspace;
  PoseMesh(coefficients, scale, positions, workspace);
}

double HandModel::InterpenetrationPenalty(const PoseCoefficients& coefficients, double scale) const {
  return SphereOverlapPenalty(keypoints_, KeypointPositions(coefficients, scale), scale);
}

std::filesystem::path DefaultHandModelPath() {
  constexpr const char* kFileName = "default_hand.hand";
  // A user's own choice of default (e.g. LibHand's model where its files are present).
  if (const char* model = std::getenv("HANDPOSE_HAND_MODEL"); model != nullptr && *model != '\0') {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(model, ec)) throw Error(std::string("HANDPOSE_HAND_MODEL=") + model + ": no such file");
    return model;
  }
  std::vector<std::filesystem::path> places;
  if (const char* dir = std::getenv("HANDPOSE_DATA_DIR"); dir != nullptr && *dir != '\0') places.emplace_back(dir);
  places.emplace_back(HANDPOSE_INSTALLED_DATA_DIR);
  places.emplace_back(HANDPOSE_SOURCE_DATA_DIR);
  std::string searched;
  for (const std::filesystem::path& place : places) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(place / kFileName, ec)) return place / kFileName;
    searched += (searched.empty() ? "" : ", ") + place.string();
  }
  throw Error(std::string("the default hand model ") + kFileName + " is in none of: " + searched);
}

HandModel LoadHandModel(const std::filesystem::path& path, const HandModelOptions& options) {
  options.Check();
  if (path.extension() == ".hand") return ReadHandModelFile(path);
  MeshImportOptions import;
  import.millimetres_per_unit = options.millimetres_per_unit;
  // LibHand's COLLADA files say "1 metre" a unit but are drawn at 58 mm a unit.
  if (import.millimetres_per_unit == 0 && path.extension() == ".dae") {
    import.millimetres_per_unit = kLibHandMillimetresPerUnit;
  }
  const ImportedSkinnedMesh mesh = LoadSkinnedMesh(path, import);
  try {
    return HandModel(mesh, NyuKeypointDefinitions());
  } catch (const Error& e) {
    ThrowFileError(path, e.what());
  }
}

}  // namespace handpose
