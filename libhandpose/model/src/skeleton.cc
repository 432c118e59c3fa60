#include "handpose/model/skeleton.h"

#include <unordered_set>

#include "handpose/core/error.h"

namespace handpose {

Skeleton::Skeleton(std::vector<Joint> joints) : joints_(std::move(joints)) {
  std::unordered_set<std::string> names;
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const Joint& joint = joints_[j];
    CheckInput(!joint.name.empty(), "skeleton", "joint " + std::to_string(j) + " has no name");
    CheckInput(names.insert(joint.name).second, "skeleton", "joint name '" + joint.name + "' is used twice");
    CheckInput(joint.parent >= -1 && joint.parent < static_cast<int>(j), "skeleton",
               "joint '" + joint.name + "' must come after its parent");
    CheckInput(joint.rest_local.matrix().allFinite() && joint.inverse_bind.matrix().allFinite(), "skeleton",
               "joint '" + joint.name + "' has a non-finite transform");
  }
}

int Skeleton::Find(std::string_view name) const {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    if (joints_[j].name == name) return static_cast<int>(j);
  }
  return -1;
}

int Skeleton::Require(std::string_view name, std::string_view context) const {
  const int index = Find(name);
  if (index < 0) throw Error(std::string(context) + ": the skeleton has no joint '" + std::string(name) + "'");
  return index;
}

bool Skeleton::IsInChain(int ancestor, int descendant) const {
  for (int j = descendant; j >= 0; j = joints_[static_cast<std::size_t>(j)].parent) {
    if (j == ancestor) return true;
  }
  return false;
}

void Skeleton::ForwardKinematics(const std::vector<Eigen::Affine3d>& local, const Eigen::Affine3d& root_transform,
                                 std::vector<Eigen::Affine3d>& global) const {
  global.resize(joints_.size());
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const int parent = joints_[j].parent;
    global[j] = (parent < 0 ? root_transform : global[static_cast<std::size_t>(parent)]) * local[j];
  }
}

std::vector<Eigen::Affine3d> Skeleton::RestLocalTransforms() const {
  std::vector<Eigen::Affine3d> local;
  local.reserve(joints_.size());
  for (const Joint& joint : joints_) local.push_back(joint.rest_local);
  return local;
}

}  // namespace handpose
