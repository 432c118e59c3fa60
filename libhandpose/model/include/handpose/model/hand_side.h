// Which hand a model or a track is: handpose's models are right hands, and a left hand is the mirror
// image of the right one (MirrorHandModel). Files and tools spell the sides "right" and "left".
#pragma once

#include <string>
#include <string_view>

namespace handpose {

enum class HandSide { kRight, kLeft };

// "right" or "left".
const char* HandSideName(HandSide side);

// The other side.
inline HandSide OtherHandSide(HandSide side) { return side == HandSide::kRight ? HandSide::kLeft : HandSide::kRight; }

// Parses "right" or "left"; throws Error(context: ...) naming the text otherwise.
HandSide ParseHandSide(std::string_view text, const std::string& context);

}  // namespace handpose
