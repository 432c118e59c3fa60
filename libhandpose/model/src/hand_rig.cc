#include "handpose/model/hand_rig.h"

#include "handpose/core/error.h"

namespace handpose {
namespace {

// assimp spells Blender's "Bone.001" as "Bone_001" when importing COLLADA.
int FindJoint(const Skeleton& skeleton, const std::string& name) {
  int index = skeleton.Find(name);
  if (index < 0) {
    std::string alternative = name;
    for (char& c : alternative) c = c == '.' ? '_' : c;
    index = skeleton.Find(alternative);
  }
  if (index < 0) throw Error("hand rig: the skeleton has no joint '" + name + "' (not a LibHand-style hand)");
  return index;
}

}  // namespace

HandRig::HandRig(const Skeleton& skeleton, HandSide side)
    : skeleton_(skeleton), side_(side), base_(Base(side)), rotations_(static_cast<std::size_t>(skeleton.size())) {
  using Rotations = std::vector<JointRotation>;
  const auto drive = [&](const std::string& joint, Rotations rotations) {
    rotations_[static_cast<std::size_t>(FindJoint(skeleton_, joint))] = std::move(rotations);
  };
  FindJoint(skeleton_, "metacarpals");
  drive("carpals", {{Axis::kX, coeff::kWristPhi}, {Axis::kZ, coeff::kWristTheta}});
  drive("finger5joint1", {{Axis::kY, coeff::kThumbTwist}, {Axis::kZ, coeff::kThumbTheta}, {Axis::kX, coeff::kThumbPhi}});
  drive("finger5joint2", {{Axis::kZ, coeff::kThumbK1Theta}, {Axis::kX, coeff::kThumbK1Phi}});
  drive("finger5joint3", {{Axis::kX, coeff::kThumbK2Phi}});
  const char* roots[coeff::kFingerCount] = {"Bone", "Bone.001", "Bone.002", "Bone.003"};
  for (int f = 0; f < coeff::kFingerCount; ++f) {
    const std::string finger = "finger" + std::to_string(f + 1);
    drive(roots[f], {{Axis::kZ, coeff::FingerRootTheta(f)}, {Axis::kX, coeff::FingerRootPhi(f)}});
    drive(finger + "joint1",
          {{Axis::kY, coeff::FingerTwist(f)}, {Axis::kZ, coeff::FingerTheta(f)}, {Axis::kX, coeff::FingerPhi(f)}});
    drive(finger + "joint2", {{Axis::kX, coeff::FingerKnuckleMid(f)}});
    drive(finger + "joint3", {{Axis::kX, coeff::FingerKnuckleEnd(f)}});
  }
  for (const Joint& joint : skeleton_.joints()) {
    rest_.push_back({joint.rest_local.linear(), joint.rest_local.translation()});
  }
}

int HandRig::DrivenJoint(int coefficient) const {
  for (std::size_t j = 0; j < rotations_.size(); ++j) {
    for (const JointRotation& rotation : rotations_[j]) {
      if (rotation.coefficient == coefficient) return static_cast<int>(j);
    }
  }
  return -1;
}

Eigen::Matrix3d HandRig::Base(HandSide side) {
  // Derived from the NYU fitting code: its camera frame has y up, its hand base is Rx(180 deg) after
  // assimp's up-axis correction, and its rest orientation is Euler (pi, -pi/2, 0). Expressed in
  // handpose's y-down frame, all of that is this fixed matrix (docs/model.md).
  Eigen::Matrix3d base;
  base << 0, 1, 0, 1, 0, 0, 0, 0, 1;
  if (side == HandSide::kLeft) base.row(0) *= -1;  // M B
  return base;
}

}  // namespace handpose
