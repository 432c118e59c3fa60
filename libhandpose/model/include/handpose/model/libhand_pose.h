// LibHand's named poses (../shared/data/libhand/poses/*.yml: fist, ok, pointing, ...): OpenCV
// FileStorage files (YAML or XML) with a 3x3 `rotation` of the hand and, under `hand_joints`, three
// angles per LibHand joint: bend, side and twist (radians, from the rest pose). handpose maps them onto
// its coefficients by the joint axes of the rig (hand_rig.h): bend is the rotation about the joint's x
// axis (phi, knuckles; negative flexes), side about z (theta), twist about y. LibHand lets every
// joint turn all three ways; the NYU coefficients do not (a knuckle only bends), so the components the
// coefficients cannot hold are reported, not silently dropped.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "handpose/model/pose_coefficients.h"

namespace handpose {

struct LibHandPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  // joint name -> (bend, side, twist)
  std::map<std::string, Eigen::Vector3d> joints;
};

// Throws Error naming the file for an unreadable file, a missing hand_joints section, a joint name
// LibHand's skeleton does not have, or an entry that is not three finite numbers.
LibHandPose ReadLibHandPose(const std::filesystem::path& path);

struct DroppedAngle {
  std::string joint;
  std::string component;  // "bend", "side" or "twist"
  double value = 0;
};

struct LibHandPoseCoefficients {
  PoseCoefficients coefficients;
  std::vector<DroppedAngle> dropped;  // non-zero angles no coefficient holds
};

// The pose's joint angles written into `base` (whose position and orientation are kept: LibHand's
// rotation is relative to its own camera).
LibHandPoseCoefficients LibHandPoseToCoefficients(const LibHandPose& pose, const PoseCoefficients& base);

}  // namespace handpose
