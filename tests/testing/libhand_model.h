// Hand models shared by the tests of a program, loaded once: LibHand's from ../shared/data (nullptr
// when the file is absent; tests then skip) and the project's own default hand (always there).
#pragma once

#include <string>

#include "handpose/model/hand_model.h"

namespace handpose::testing {

inline constexpr const char* kLibHandRightModel = "libhand/hand_palm_parent_medium_wrist_dec_0.05_right.dae";
inline constexpr const char* kLibHandLeftModel = "libhand/hand_palm_parent_medium_wrist_dec_0.05.dae";

const HandModel* LibHandRightModel();
const HandModel& DefaultHandModel();

}  // namespace handpose::testing
