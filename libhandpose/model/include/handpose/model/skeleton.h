// A skeleton: joints in a parent hierarchy, each with its rest transform relative to its parent and
// the inverse bind matrix that skinning needs. Joints are stored parents first, so forward kinematics
// is one pass over the array. Transforms are in the mesh's frame and millimetres.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

namespace handpose {

struct Joint {
  std::string name;
  // Index of the parent joint, -1 for the root (whose rest_local is relative to the mesh frame).
  int parent = -1;
  // Parent-from-joint transform in the rest pose.
  Eigen::Affine3d rest_local = Eigen::Affine3d::Identity();
  // Joint-from-mesh transform at bind time (COLLADA INV_BIND_MATRIX, glTF inverseBindMatrices);
  // identity for joints that no vertex is bound to.
  Eigen::Affine3d inverse_bind = Eigen::Affine3d::Identity();
  // Whether any vertex is weighted to this joint.
  bool skinned = false;
};

class Skeleton {
 public:
  Skeleton() = default;
  // Checks that parents precede children and names are unique; throws Error otherwise.
  explicit Skeleton(std::vector<Joint> joints);

  const std::vector<Joint>& joints() const { return joints_; }
  int size() const { return static_cast<int>(joints_.size()); }
  const Joint& joint(int index) const { return joints_[static_cast<std::size_t>(index)]; }

  // Index of the joint with this name, or -1.
  int Find(std::string_view name) const;
  // Index of the joint with this name; throws Error(context: no joint 'name') otherwise.
  int Require(std::string_view name, std::string_view context) const;
  // Whether joint `descendant` is `ancestor` or below it.
  bool IsInChain(int ancestor, int descendant) const;

  // Mesh-from-joint transforms of every joint given each joint's parent-from-joint transform
  // (global[j] = global[parent] * local[j]). root_transform is applied above the roots.
  void ForwardKinematics(const std::vector<Eigen::Affine3d>& local, const Eigen::Affine3d& root_transform,
                         std::vector<Eigen::Affine3d>& global) const;
  // The rest pose's local transforms.
  std::vector<Eigen::Affine3d> RestLocalTransforms() const;

 private:
  std::vector<Joint> joints_;
};

}  // namespace handpose
