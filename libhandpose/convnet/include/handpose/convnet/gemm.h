// General matrix product C = op(A) op(B) (+ C), the work-horse of the ConvNet's convolutions (through
// im2col) and fully connected layers. Operands are strided views, so transposes cost nothing to ask
// for: element (i, j) of a view is data[i * row_stride + j * col_stride].
//
// The implementation is the usual cache-blocked one (GotoBLAS): panels of A and B are packed, and a
// register-blocked micro-kernel computes 8 x 32 tiles of C with AVX-512 FMA when the CPU has it (a
// portable kernel otherwise, and for double). Work is split over column chunks of C with ParallelFor;
// each element of C is summed by one task in a fixed order of k, so the result is bit-identical for
// any thread count. Packing buffers are per thread and grow once (no allocation per call after the
// first calls of a given size).
#pragma once

#include <cstdint>

#include "handpose/core/parallel_for.h"

namespace handpose {

template <typename T>
struct MatrixRef {
  const T* data = nullptr;
  std::int64_t row_stride = 0;
  std::int64_t col_stride = 1;
};

// A row-major matrix with leading dimension ld, and the transpose of one.
template <typename T>
MatrixRef<T> RowMajor(const T* data, std::int64_t ld) {
  return {data, ld, 1};
}
template <typename T>
MatrixRef<T> Transposed(const T* data, std::int64_t ld) {
  return {data, 1, ld};
}

// C (m x n, row-major, leading dimension ldc) = A (m x k) * B (k x n), added to C when accumulate.
template <typename T>
void Gemm(std::int64_t m, std::int64_t n, std::int64_t k, MatrixRef<T> a, MatrixRef<T> b, bool accumulate, T* c,
          std::int64_t ldc, const ParallelOptions& parallel = {});

// Whether the float kernels use AVX-512 (F, BW and VL): the CPU has it and the environment variable
// HANDPOSE_DISABLE_AVX512 is unset or empty (read once).
bool GemmUsesAvx512();

}  // namespace handpose
