// The community's joint text format for NYU results (published predictions and ground-truth labels):
// one frame a line, num_joints x (u v d) separated by white space, in pixels and millimetres. With
// the 14 NYU evaluation joints a line holds 42 numbers.
#pragma once

#include <filesystem>

#include "handpose/core/joint_frames.h"

namespace handpose {

// Reads every non-empty line; throws Error naming the file and line on a wrong count or a value that
// is not a finite number.
JointFrames ReadJointsText(const std::filesystem::path& path, int num_joints = 14);

// Writes frames (each num_joints x 3) one line each with 3 decimals, atomically.
void WriteJointsText(const std::filesystem::path& path, const JointFrames& frames);

}  // namespace handpose
