// HandModel: everything the later stages need to pose a hand from the 42 coefficients: the skinned
// mesh, the rig (which coefficient turns which joint), the 36 keypoints with their bounding spheres,
// and posing functions for keypoints (templated, for solvers) and for the whole mesh (LBS). A model is
// a right or a left hand (hand_rig.h: the left is the right's mirror image); MirrorHandModel makes one
// from the other.
#pragma once

#include <filesystem>
#include <vector>

#include "handpose/model/hand_keypoints.h"
#include "handpose/model/hand_rig.h"
#include "handpose/model/hand_side.h"
#include "handpose/model/linear_blend_skinning.h"
#include "handpose/model/load_skinned_mesh.h"

namespace handpose {

// LibHand's model unit: its palm (PALM_1 to PALM_2) is 0.61 units wide and 35.3 mm in the NYU labels.
inline constexpr double kLibHandMillimetresPerUnit = 58.0;

struct HandModelOptions {
  // Millimetres per model unit of imported files; 0 picks kLibHandMillimetresPerUnit for COLLADA
  // (LibHand's files) and the file's own unit (metres) for glTF.
  double millimetres_per_unit = 0;

  void Check() const;
};

// Where a model came from, for reports and for mapping raw-space keypoint offsets.
struct HandModelSource {
  // Distinct vertex positions of the source file and triangles detached at non-manifold spots
  // (ImportedSkinnedMesh); for models read from handpose's own files, those of the mesh itself.
  int source_vertex_count = 0;
  int detached_triangles = 0;
  double millimetres_per_unit = 1;
  Eigen::Affine3d source_to_model = Eigen::Affine3d::Identity();
};

class HandModel {
 public:
  HandModel(SkinnedMesh mesh, std::vector<Keypoint> keypoints, HandModelSource source,
            HandSide side = HandSide::kRight);
  // An imported mesh with keypoints placed from their definitions.
  HandModel(const ImportedSkinnedMesh& mesh, const std::vector<KeypointDefinition>& keypoints);

  const SkinnedMesh& mesh() const { return mesh_; }
  const HandModelSource& source() const { return source_; }
  const HandRig& rig() const { return rig_; }
  HandSide side() const { return rig_.side(); }
  const std::vector<Keypoint>& keypoints() const { return keypoints_; }
  // Index of a keypoint by name, or -1.
  int FindKeypoint(const std::string& name) const;

  // Camera-frame positions (mm) of all keypoints for the coefficients and per-user scale.
  template <typename T>
  void PoseKeypoints(const T* coefficients, const T& scale, std::vector<RigidTransform<T>>& joints,
                     std::vector<Eigen::Matrix<T, 3, 1>>& positions) const {
    rig_.Pose(coefficients, scale, joints);
    positions.resize(keypoints_.size());
    for (std::size_t k = 0; k < keypoints_.size(); ++k) {
      positions[k] = joints[static_cast<std::size_t>(keypoints_[k].joint)] * keypoints_[k].local.cast<T>();
    }
  }
  std::vector<Eigen::Vector3d> KeypointPositions(const PoseCoefficients& coefficients, double scale = 1.0) const;

  // Buffers PoseMesh reuses between calls, so that posing in a loop allocates nothing.
  struct PoseWorkspace {
    std::vector<RigidTransform<double>> joints;
    std::vector<SkinningMatrix> skinning;
  };
  // Camera-frame vertex positions (3 x V, mm) for the coefficients, by linear blend skinning.
  void PoseMesh(const PoseCoefficients& coefficients, double scale, Eigen::Matrix3Xf& positions,
                PoseWorkspace& workspace) const;
  void PoseMesh(const PoseCoefficients& coefficients, double scale, Eigen::Matrix3Xf& positions) const;

  // P(C) (SphereOverlapPenalty) at the posed keypoints.
  double InterpenetrationPenalty(const PoseCoefficients& coefficients, double scale = 1.0) const;

 private:
  SkinnedMesh mesh_;
  HandModelSource source_;
  HandRig rig_;
  std::vector<Keypoint> keypoints_;
  LinearBlendSkinning skinning_;
};

// The default model: the file named by $HANDPOSE_HAND_MODEL when set (LibHand's .dae where its files
// are present), otherwise the embedded data/default_hand.hand (make-hand-model's output), looked for
// in $HANDPOSE_DATA_DIR, the installed share/handpose and the source tree. Throws Error naming the
// places searched when it is in none.
std::filesystem::path DefaultHandModelPath();

// Loads a hand model: handpose's own .hand file (hand_model_file.h), or a LibHand-style COLLADA or
// glTF file, which gets the NYU keypoints.
HandModel LoadHandModel(const std::filesystem::path& path, const HandModelOptions& options = {});

}  // namespace handpose
