// The NYU Hand Pose Dataset's keypoints: 36 per frame (joint_names of joint_data.mat; F1 is the
// little finger, F4 the index, TH the thumb, KNU3_A a fingertip), of which 14 are evaluated. Published
// predictions and ground-truth label files list those 14, in the order of NyuEvaluationJointIndices.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace handpose {

inline constexpr int kNyuJointCount = 36;
inline constexpr int kNyuEvaluationJointCount = 14;

// Indices into the 36 NYU keypoints of the 14 evaluation joints, in label-file order.
const std::array<int, kNyuEvaluationJointCount>& NyuEvaluationJointIndices();

// The 36 NYU joint names in dataset order (F1_KNU3_A, F1_KNU3_B, ..., PALM_6).
const std::vector<std::string>& NyuJointNames();

// The names of the 14 evaluation joints, in label-file order.
std::vector<std::string> NyuEvaluationJointNames();

}  // namespace handpose
