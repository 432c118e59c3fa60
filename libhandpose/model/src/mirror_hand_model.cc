#include "handpose/model/mirror_hand_model.h"

namespace handpose {

HandModel MirrorHandModel(const HandModel& model) {
  return HandModel(model.mesh(), model.keypoints(), model.source(), OtherHandSide(model.side()));
}

HandModel HandModelForSide(const HandModel& model, HandSide side) {
  return side == model.side() ? model : MirrorHandModel(model);
}

}  // namespace handpose
