// Rectified linear unit, y = max(x, 0), forward and backward. The backward pass reads the forward
// output (y > 0 exactly where x > 0), so the forward pass may run in place.
#pragma once

#include <cstdint>

namespace handpose {

template <typename T>
void ReluForward(std::int64_t count, const T* x, T* y) {
  for (std::int64_t i = 0; i < count; ++i) y[i] = x[i] > T(0) ? x[i] : T(0);
}

// d_x = d_y where y > 0, else 0 (in place allowed: d_x == d_y).
template <typename T>
void ReluBackward(std::int64_t count, const T* y, const T* d_y, T* d_x) {
  for (std::int64_t i = 0; i < count; ++i) d_x[i] = y[i] > T(0) ? d_y[i] : T(0);
}

}  // namespace handpose
