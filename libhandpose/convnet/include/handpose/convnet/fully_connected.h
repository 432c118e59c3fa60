// Fully connected layer y = x W^T + b over a batch, forward and backward, on Gemm. x is batch x in,
// W is out x in (row-major: one output's weights contiguous, as the batch-1 inference streams them),
// y is batch x out.
#pragma once

#include <cstdint>

#include "handpose/core/parallel_for.h"

namespace handpose {

template <typename T>
void FullyConnectedForward(int batch, std::int64_t inputs, std::int64_t outputs, const T* x, const T* weights,
                           const T* bias, T* y, const ParallelOptions& parallel = {});

// d_weights and d_bias (overwritten) summed over the batch; d_x (overwritten) unless null.
template <typename T>
void FullyConnectedBackward(int batch, std::int64_t inputs, std::int64_t outputs, const T* x, const T* weights,
                            const T* d_y, T* d_weights, T* d_bias, T* d_x, const ParallelOptions& parallel = {});

}  // namespace handpose
