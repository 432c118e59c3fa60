// A pose's mirror image through the camera's x = 0 plane (x -> -x), as the other hand's coefficients:
// the position's x and the orientation's y and z change sign (M R(w) M = R(-M w) for M = diag(-1, 1, 1)),
// the articulation is the same. A right hand posed by C and a left hand posed by MirrorPoseCoefficients(C)
// are mirror images of each other (hand_rig.h); applied twice it gives C back. In the image, the mirror
// takes u to 2 cx - u.
#pragma once

#include "handpose/model/pose_coefficients.h"

namespace handpose {

PoseCoefficients MirrorPoseCoefficients(const PoseCoefficients& coefficients);

}  // namespace handpose
