// The users of a dataset's manifest.json (synth writes one; docs/formats.md): each user's run of
// frames and the hand shape that made them. A run of frames is what a real capture knows too; the
// shape is the synthetic set's truth, which a real capture does not have: fit-dataset takes it only
// when asked by name (--oracle-shape), for a comparison.
#pragma once

#include <filesystem>
#include <vector>

#include "handpose/model/hand_shape.h"

namespace handpose {

struct DatasetUser {
  int first_frame = 1;  // 1-based, inclusive
  int last_frame = 1;
  HandShape shape;
};

// The "users" array of a manifest (empty when it has none). Throws Error naming the file for JSON that
// does not parse, a user without its fields, frames out of order or past 10^6, a scale outside
// [0.25, 4], finger lengths outside FingerLengths' bounds or a thickness beyond +-50 mm.
std::vector<DatasetUser> ReadDatasetUsers(const std::filesystem::path& manifest_path);

}  // namespace handpose
