// Per-user finger lengths: the non-optimised shape parameters beside the global scale. Each finger's
// middle and distal phalanges (joint2 and joint3 of the rig, and the thumb's) are lengthened by a
// factor: the rest offsets of those joints from their parents and the offsets of the keypoints on
// them grow by it. Vertices follow their bones by skinning, so the mesh stretches with the bones.
// Fit once per user (e.g. from the first frames), then keep fixed, like the scale.
#pragma once

#include <array>

#include "handpose/model/hand_model.h"

namespace handpose {

struct FingerLengths {
  // F0 (little) .. F3 (index), then the thumb; 1 = the model's own length.
  std::array<double, coeff::kFingerCount + 1> factor = {1, 1, 1, 1, 1};

  void Check() const;
};

HandModel ScaleFingerLengths(const HandModel& model, const FingerLengths& lengths);

}  // namespace handpose
