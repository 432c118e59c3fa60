// The LibHand hand model from ../shared/data, loaded once per test program (loading takes ~20 ms, and
// many model tests share it). Returns nullptr when the file is absent; tests then skip.
#pragma once

#include <string>

#include "handpose/model/hand_model.h"

namespace handpose::testing {

inline constexpr const char* kLibHandRightModel = "libhand/hand_palm_parent_medium_wrist_dec_0.05_right.dae";
inline constexpr const char* kLibHandLeftModel = "libhand/hand_palm_parent_medium_wrist_dec_0.05.dae";

const HandModel* LibHandRightModel();

}  // namespace handpose::testing
