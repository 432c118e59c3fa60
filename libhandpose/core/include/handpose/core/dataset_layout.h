// File names of a depth dataset in the NYU Hand Pose Dataset's layout, which handpose's own datasets
// share so that NYU tools read them:
//   depth_<camera>_<frame:07d>.png      depth, NYU's packed RGB (handpose writes the same encoding)
//   rgb_<camera>_<frame:07d>.png        colour
//   synthdepth_<camera>_<frame:07d>.png depth rendered from the fitted model
//   mask_<camera>_<frame:07d>.png       hand mask (handpose's synthetic datasets; not in NYU's)
//   joint_data.mat                      keypoints of every camera and frame
// Cameras and frames are numbered from 1, as in the file names.
#pragma once

#include <filesystem>
#include <string>

namespace handpose {

enum class FrameKind { kDepth, kRgb, kSynthDepth, kMask };

// "depth_1_0000001.png" for (kDepth, camera 1, frame 1).
std::string DatasetFrameFileName(FrameKind kind, int camera, int frame);

inline constexpr const char* kJointDataFileName = "joint_data.mat";

}  // namespace handpose
