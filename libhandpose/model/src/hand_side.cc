#include "handpose/model/hand_side.h"

#include "handpose/core/error.h"

namespace handpose {

const char* HandSideName(HandSide side) { return side == HandSide::kLeft ? "left" : "right"; }

HandSide ParseHandSide(std::string_view text, const std::string& context) {
  if (text == "right") return HandSide::kRight;
  if (text == "left") return HandSide::kLeft;
  throw Error(context + ": hand side '" + std::string(text) + "' is neither 'right' nor 'left'");
}

}  // namespace handpose
