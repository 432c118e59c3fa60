// Keypoints of a sequence of frames: one num_joints x 3 matrix per frame, rows (u, v, d) in pixels and
// millimetres, or (x, y, z) in millimetres. The common currency of the NYU files, the evaluation, and
// later the ConvNet and IK stages.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace handpose {

using JointFrame = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using JointFrames = std::vector<JointFrame>;

}  // namespace handpose
