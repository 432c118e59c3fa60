// How the IK's solvers see the pose: as the 23 parameters of the reduction (reduced_pose.h) or all 42
// coefficients, with the joint angles (WRIST_THETA on) held within their bounds, where Phi(C) is
// zero, and position and orientation free. Shared by the LM of the IK, the depth refinement and the
// swarm's search box.
#pragma once

#include <Eigen/Core>

#include "handpose/model/pose_coefficients.h"

namespace handpose {

// The coefficient that parameter `parameter` stands for.
int CoefficientOfParameter(bool reduced, int parameter);

// The coefficients with their angles clamped into their bounds.
PoseCoefficients ClampAnglesToBounds(const PoseCoefficients& coefficients);

// Bounds of the parameters: the angles' own, +-infinity for position and orientation.
void AngleBoundsOfParameters(bool reduced, Eigen::VectorXd& lower, Eigen::VectorXd& upper);

}  // namespace handpose
