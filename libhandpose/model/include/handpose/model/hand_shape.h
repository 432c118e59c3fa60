// A user's hand shape, beside the pose: the global scale, the five finger lengths and the thickness of
// the hand's surface. The pose coefficients move the hand; the shape says whose hand it is and stays
// the same over all of that user's frames. ApplyHandShape makes the user's model from a base model
// (lengths and thickness); the scale is applied where the model is posed, as the scale argument of
// HandModel::KeypointPositions and the renderers, as it always has been.
#pragma once

#include "handpose/model/hand_model.h"
#include "handpose/model/scale_finger_lengths.h"

namespace handpose {

struct HandShape {
  // The whole hand about the wrist; 1 = the model's own size. Within [0.25, 4].
  double scale = 1;
  // Each finger's middle and distal phalanges (scale_finger_lengths.h).
  FingerLengths finger_lengths;
  // The surface moved along its normals, mm at scale 1 (thicken_hand_mesh.h). Within (-10, 10).
  double thickness_offset_mm = 0;

  void Check() const;
};

// The base model with the shape's finger lengths and thickness (not its scale: see above).
HandModel ApplyHandShape(const HandModel& model, const HandShape& shape);

}  // namespace handpose
