// Non-overlapping max pooling (window = stride = pool) of channels x side x side maps, forward and
// backward. The forward pass records where each maximum came from (index within the channel's map;
// the first of equal values wins), and the backward pass routes each gradient there alone.
#pragma once

#include <cstdint>

namespace handpose {

// output: channels x (side / pool)^2; argmax the same size. side must be a multiple of pool.
template <typename T>
void MaxPoolForward(int channels, int side, int pool, const T* input, T* output, std::int32_t* argmax);

// d_input (channels x side^2) is overwritten: d_output at each argmax, 0 elsewhere.
template <typename T>
void MaxPoolBackward(int channels, int side, int pool, const T* d_output, const std::int32_t* argmax, T* d_input);

}  // namespace handpose
