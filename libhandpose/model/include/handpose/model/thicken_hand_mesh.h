// Per-user hand thickness: the non-optimised shape parameter beside the scale and the finger lengths.
// Every rest vertex moves along its vertex normal by offset_mm (negative: thinner), so fingers and
// palm gain girth alike while the bones, the skin weights and the keypoints stay; skinning then poses
// the thicker surface like the original. People's hands differ in girth at equal bone lengths (the
// project's default hand is slimmer than LibHand's: its palm is ~63 mm wide at scale 1, LibHand's
// ~85 mm), and a forest or ConvNet trained on one girth misses hands of another.
#pragma once

#include "handpose/model/hand_model.h"

namespace handpose {

// Throws Error unless |offset_mm| < 10 (a larger offset folds the fingers' surfaces into each other).
HandModel ThickenHandMesh(const HandModel& model, double offset_mm);

}  // namespace handpose
