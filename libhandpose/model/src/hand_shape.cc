#include "handpose/model/hand_shape.h"

#include <cmath>

#include "handpose/core/error.h"
#include "handpose/model/thicken_hand_mesh.h"

namespace handpose {

void HandShape::Check() const {
  CheckInput(std::isfinite(scale) && scale >= 0.25 && scale <= 4, "HandShape", "scale must lie in [0.25, 4]");
  finger_lengths.Check();
  CheckInput(std::isfinite(thickness_offset_mm) && std::abs(thickness_offset_mm) < 10, "HandShape",
             "thickness_offset_mm must lie in (-10, 10): a larger offset folds the fingers' surfaces into each other");
}

HandModel ApplyHandShape(const HandModel& model, const HandShape& shape) {
  shape.Check();
  HandModel shaped = ScaleFingerLengths(model, shape.finger_lengths);
  if (shape.thickness_offset_mm != 0) shaped = ThickenHandMesh(shaped, shape.thickness_offset_mm);
  return shaped;
}

}  // namespace handpose
