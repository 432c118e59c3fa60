// The largest magnitude a coordinate read from a file may have: a keypoint, a position or a pose
// coefficient beyond a million (pixels, millimetres, radians) is no capture's, but damaged or
// mis-scaled data. Readers of keypoints and poses refuse it with the file's one-line error, since a
// finite but absurd value (1e300 px) otherwise passes the finiteness checks and ends as a solver's
// failure or an inf in a report.
#pragma once

#include <cmath>

namespace handpose {

inline constexpr double kMaxPlausibleCoordinate = 1e6;

inline bool IsPlausibleCoordinate(double value) {
  return std::isfinite(value) && std::abs(value) <= kMaxPlausibleCoordinate;
}

}  // namespace handpose
