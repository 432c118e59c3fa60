// One target of the inverse kinematics (paper section 6): where a model keypoint should appear in the
// depth image, as (u, v, d) when a depth reading was found at the keypoint's image position, or as
// (u, v) alone where there was none (a "2D target"), with the ConvNet's confidence as its weight.
#pragma once

#include <Eigen/Core>

namespace handpose {

struct IkTarget {
  // Index into HandModel::keypoints().
  int keypoint = 0;
  // (u, v) in pixels of the full image; d in mm when has_depth, otherwise ignored.
  Eigen::Vector3d uvd = Eigen::Vector3d::Zero();
  bool has_depth = false;
  // Weight of the target in the objective (the heat map's confidence), >= 0.
  double confidence = 1.0;
};

}  // namespace handpose
