#include "handpose/convnet/max_pool.h"

#include <algorithm>

namespace handpose {

template <typename T>
void MaxPoolForward(int channels, int side, int pool, const T* input, T* output, std::int32_t* argmax) {
  const int out = side / pool;
  for (int c = 0; c < channels; ++c) {
    const T* plane = input + static_cast<std::int64_t>(c) * side * side;
    for (int oy = 0; oy < out; ++oy) {
      for (int ox = 0; ox < out; ++ox) {
        std::int32_t best = (oy * pool) * side + ox * pool;
        T best_value = plane[best];
        for (int dy = 0; dy < pool; ++dy) {
          const std::int32_t row = (oy * pool + dy) * side + ox * pool;
          for (int dx = 0; dx < pool; ++dx) {
            if (plane[row + dx] > best_value) {
              best_value = plane[row + dx];
              best = row + dx;
            }
          }
        }
        const std::int64_t o = (static_cast<std::int64_t>(c) * out + oy) * out + ox;
        output[o] = best_value;
        argmax[o] = best;
      }
    }
  }
}

template <typename T>
void MaxPoolBackward(int channels, int side, int pool, const T* d_output, const std::int32_t* argmax, T* d_input) {
  const int out = side / pool;
  std::fill(d_input, d_input + static_cast<std::int64_t>(channels) * side * side, T(0));
  for (int c = 0; c < channels; ++c) {
    T* plane = d_input + static_cast<std::int64_t>(c) * side * side;
    for (int o = 0; o < out * out; ++o) {
      const std::int64_t index = static_cast<std::int64_t>(c) * out * out + o;
      plane[argmax[index]] += d_output[index];
    }
  }
}

template void MaxPoolForward<float>(int, int, int, const float*, float*, std::int32_t*);
template void MaxPoolForward<double>(int, int, int, const double*, double*, std::int32_t*);
template void MaxPoolBackward<float>(int, int, int, const float*, const std::int32_t*, float*);
template void MaxPoolBackward<double>(int, int, int, const double*, const std::int32_t*, double*);

}  // namespace handpose
