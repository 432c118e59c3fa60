// A cold start for the IK when there is no previous frame: the rest pose aligned rigidly (Horn/Kabsch,
// model/fit_keypoints.h AlignRestPose) to the targets back-projected into the camera frame. 3D targets
// back-project at their depth; 2D targets at the median depth of the 3D ones (default_depth_mm when
// there is none), so that a frame with only the palm's depth still gets a sensible placement.
#pragma once

#include <vector>

#include "handpose/ik/ik_objective.h"

namespace handpose {

// Throws Error when there are fewer than three targets.
PoseCoefficients InitialIkPose(const IkObjective& objective, const std::vector<IkTarget>& targets, double scale,
                               double default_depth_mm = 600);

}  // namespace handpose
