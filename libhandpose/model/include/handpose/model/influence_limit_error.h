// What keeping only the strongest k influences a vertex costs (GPU skinning takes 4, LibHand has up
// to 9): vertices are posed with all influences and with the limited set over random poses inside the
// coefficient bounds, and the displacement between the two is measured.
#pragma once

#include <cstdint>

#include "handpose/model/hand_model.h"

namespace handpose {

struct InfluenceLimitError {
  int max_influences = 4;
  int vertices_changed = 0;     // vertices that had more than max_influences
  double max_error_mm = 0;      // largest displacement over all poses and vertices
  double mean_error_mm = 0;     // mean over poses of the changed vertices' displacement
};

InfluenceLimitError MeasureInfluenceLimitError(const HandModel& model, int max_influences, int poses = 200,
                                               std::uint64_t seed = 1);

}  // namespace handpose
