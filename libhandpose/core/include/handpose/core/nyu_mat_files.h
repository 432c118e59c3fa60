// The NYU Hand Pose Dataset's .mat files.
//  - joint_data.mat: joint_names (1 x 36 cell), joint_uvd and joint_xyz (cameras x frames x 36 x 3).
//    joint_xyz is in NYU's y-up convention (camera_presets.h converts).
//  - test_predictions.mat: the paper's ConvNet output, pred_joint_uvconf (1 x frames x 36 x 3 of u, v,
//    confidence; non-zero only at the 14 evaluation joints) and conv_joint_names.
// handpose reads both and writes joint_data.mat so that NYU tools read its labels.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "handpose/core/joint_frames.h"

namespace handpose {

struct NyuJointData {
  std::vector<std::string> joint_names;  // 36 names
  std::vector<JointFrames> joint_uvd;    // [camera][frame]: 36 x (u, v, d)
  std::vector<JointFrames> joint_xyz;    // [camera][frame]: 36 x (x, y, z), NYU y-up
};

NyuJointData ReadNyuJointData(const std::filesystem::path& path);
void WriteNyuJointData(const std::filesystem::path& path, const NyuJointData& data);

struct NyuPredictions {
  std::vector<std::string> joint_names;  // conv_joint_names (may be empty)
  JointFrames uvconf;                    // [frame]: 36 x (u, v, confidence)
};

NyuPredictions ReadNyuPredictions(const std::filesystem::path& path);
void WriteNyuPredictions(const std::filesystem::path& path, const NyuPredictions& predictions);

}  // namespace handpose
