// The other hand: the same mesh, skeleton and keypoints with the rig's base mirrored (hand_rig.h), so
// that a left hand is tracked, rendered and synthesised with the right hand's model and vice versa.
// Posed by MirrorPoseCoefficients(C), the mirrored model is the mirror image of the model posed by C.
#pragma once

#include "handpose/model/hand_model.h"

namespace handpose {

HandModel MirrorHandModel(const HandModel& model);

// The model for a side: model itself when it is that side, otherwise its mirror image.
HandModel HandModelForSide(const HandModel& model, HandSide side);

}  // namespace handpose
