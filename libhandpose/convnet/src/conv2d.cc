#include "handpose/convnet/conv2d.h"

#include <algorithm>

#include "handpose/convnet/gemm.h"

namespace handpose {

template <typename T>
void Im2Col(const ConvShape& shape, const T* input, T* col) {
  const int f = shape.filter, in = shape.in_side, out = shape.out_side();
  for (int c = 0; c < shape.in_channels; ++c) {
    for (int dy = 0; dy < f; ++dy) {
      for (int dx = 0; dx < f; ++dx) {
        T* row = col + ((static_cast<std::int64_t>(c) * f + dy) * f + dx) * out * out;
        const T* source = input + (static_cast<std::int64_t>(c) * in + dy) * in + dx;
        for (int oy = 0; oy < out; ++oy) std::copy(source + oy * in, source + oy * in + out, row + oy * out);
      }
    }
  }
}

template <typename T>
void ConvForward(const ConvShape& shape, const T* input, const T* weights, const T* bias, T* col, T* output,
                 const ParallelOptions& parallel) {
  Im2Col(shape, input, col);
  const std::int64_t k = shape.col_rows(), n = shape.col_cols();
  Gemm<T>(shape.out_channels, n, k, RowMajor(weights, k), RowMajor<T>(col, n), false, output, n, parallel);
  for (int o = 0; o < shape.out_channels; ++o) {
    T* row = output + o * n;
    const T b = bias[o];
    for (std::int64_t j = 0; j < n; ++j) row[j] += b;
  }
}

template <typename T>
void ConvBackward(const ConvShape& shape, const T* col, const T* weights, const T* d_output, T* d_weights, T* d_bias,
                  T* d_input, T* d_col, const ParallelOptions& parallel) {
  const std::int64_t k = shape.col_rows(), n = shape.col_cols();
  const int oc = shape.out_channels;
  // d_weights^T (k x oc) = col (k x n) * d_output^T (n x oc): this way round the long operand (col)
  // is read in place (about twice as fast as packing its transpose), then transposed (small).
  Gemm<T>(k, oc, n, RowMajor(col, n), Transposed(d_output, n), false, d_col, oc, parallel);
  for (int o = 0; o < oc; ++o) {
    for (std::int64_t i = 0; i < k; ++i) d_weights[o * k + i] = d_col[i * oc + o];
  }
  for (int o = 0; o < oc; ++o) {
    T sum = 0;
    for (std::int64_t j = 0; j < n; ++j) sum += d_output[o * n + j];
    d_bias[o] = sum;
  }
  if (d_input == nullptr) return;
  // d_col (k x n) = weights^T (k x oc) * d_output (oc x n), then scattered back onto the image.
  Gemm<T>(k, n, oc, Transposed(weights, k), RowMajor(d_output, n), false, d_col, n, parallel);
  const int f = shape.filter, in = shape.in_side, out = shape.out_side();
  std::fill(d_input, d_input + static_cast<std::int64_t>(shape.in_channels) * in * in, T(0));
  for (int c = 0; c < shape.in_channels; ++c) {
    for (int dy = 0; dy < f; ++dy) {
      for (int dx = 0; dx < f; ++dx) {
        const T* row = d_col + ((static_cast<std::int64_t>(c) * f + dy) * f + dx) * out * out;
        T* target = d_input + (static_cast<std::int64_t>(c) * in + dy) * in + dx;
        for (int oy = 0; oy < out; ++oy) {
          T* line = target + oy * in;
          const T* source = row + oy * out;
          for (int ox = 0; ox < out; ++ox) line[ox] += source[ox];
        }
      }
    }
  }
}

template void Im2Col<float>(const ConvShape&, const float*, float*);
template void Im2Col<double>(const ConvShape&, const double*, double*);
template void ConvForward<float>(const ConvShape&, const float*, const float*, const float*, float*, float*,
                                 const ParallelOptions&);
template void ConvForward<double>(const ConvShape&, const double*, const double*, const double*, double*, double*,
                                  const ParallelOptions&);
template void ConvBackward<float>(const ConvShape&, const float*, const float*, const float*, float*, float*, float*,
                                  float*, const ParallelOptions&);
template void ConvBackward<double>(const ConvShape&, const double*, const double*, const double*, double*, double*,
                                   double*, double*, const ParallelOptions&);

}  // namespace handpose
