// Keypoint targets from NYU-style labels: the 14 evaluation joints of a frame, (u, v, d) in the NYU
// label order, back-projected through the camera onto the model keypoints of the same names.
#pragma once

#include <vector>

#include "handpose/core/camera.h"
#include "handpose/core/joint_frames.h"
#include "handpose/model/fit_keypoints.h"

namespace handpose {

// Throws Error if the frame does not hold 14 joints, a joint has no depth or the model lacks one of
// the NYU keypoints.
std::vector<KeypointTarget> NyuEvaluationTargets(const HandModel& model, const JointFrame& uvd,
                                                 const CameraIntrinsics& camera);

}  // namespace handpose
