// y = W x + b (then ReLU if asked) for one input vector: the fully connected layers at batch 1. The
// product is bound by memory bandwidth, not arithmetic: each weight is used once per frame. So W is
// streamed row-major exactly once against an x that stays in cache, in fixed blocks of 64 rows spread
// over all cores (each y entry is one task's sum in a fixed order: thread-count independent). Weights
// are fp32 (four rows at a time), bfloat16 (half the bytes; 32 weights a step widened to fp32 in
// registers by a shift and a mask) or int8 with a scale per row (a quarter of the bytes; 16 weights a
// step sign-extended and converted); accumulation is always fp32. AVX-512 kernels where the CPU has
// them, portable loops otherwise.
#pragma once

#include <cstdint>

#include "handpose/convnet/int8_rows.h"
#include "handpose/core/parallel_for.h"

namespace handpose {

void MatrixVector(std::int64_t rows, std::int64_t cols, const float* weights, const float* x, const float* bias,
                  bool relu, float* y, const ParallelOptions& parallel = {});

// weights in bfloat16 (bfloat16.h).
void MatrixVector(std::int64_t rows, std::int64_t cols, const std::uint16_t* weights, const float* x, const float* bias,
                  bool relu, float* y, const ParallelOptions& parallel = {});

// weights quantized row by row (int8_rows.h): y = diag(scales) Q x + bias.
void MatrixVector(const Int8Rows& weights, const float* x, const float* bias, bool relu, float* y,
                  const ParallelOptions& parallel = {});

}  // namespace handpose
