// Reads a file of keypoints for evaluation, whatever its format, as the 14 NYU evaluation joints:
//  - the joint text format (joints_text.h): 14 x (u, v, d) a line;
//  - test_predictions.mat (pred_joint_uvconf): u, v of the 14 joints, no depth;
//  - joint_data.mat (joint_uvd): the 14 joints of one camera, with depth.
#pragma once

#include <filesystem>
#include <string>

#include "handpose/core/joint_frames.h"

namespace handpose {

struct JointFile {
  std::string name;          // the file's stem, used as the method's name in reports and plots
  JointFrames uvd;           // [frame]: 14 x (u, v, d); d = 0 when has_depth is false
  bool has_depth = false;
};

// camera: which camera of a joint_data.mat to take (1-based).
JointFile LoadJointFile(const std::filesystem::path& path, int camera = 1);

}  // namespace handpose
