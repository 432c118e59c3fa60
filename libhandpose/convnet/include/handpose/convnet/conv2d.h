// Valid 2D convolution of one image (channels x side x side, row-major) with a bank of square filters,
// forward and backward, through im2col and Gemm: the image's patches become the columns of a
// (in_channels * filter^2) x (out_side^2) matrix, so the convolution is one matrix product
// weights (out_channels x in_channels * filter^2) * col. Like Torch's SpatialConvolution, the filter is
// not flipped (cross-correlation). Templated on float (training, inference) and double (gradient checks).
#pragma once

#include <cstdint>

#include "handpose/core/parallel_for.h"

namespace handpose {

struct ConvShape {
  int in_channels = 1;
  int in_side = 1;
  int out_channels = 1;
  int filter = 1;

  int out_side() const { return in_side - filter + 1; }
  // Rows and columns of the im2col matrix.
  std::int64_t col_rows() const { return static_cast<std::int64_t>(in_channels) * filter * filter; }
  std::int64_t col_cols() const { return static_cast<std::int64_t>(out_side()) * out_side(); }
  std::int64_t weight_count() const { return out_channels * col_rows(); }
  // Values of the backward pass's scratch: col_rows() x max(col_cols(), out_channels).
  std::int64_t backward_scratch_size() const {
    return col_rows() * (col_cols() > out_channels ? col_cols() : out_channels);
  }
};

// col[(c * filter + dy) * filter + dx][oy * out + ox] = input[c][oy + dy][ox + dx].
template <typename T>
void Im2Col(const ConvShape& shape, const T* input, T* col);

// output (out_channels x out_side^2) = weights * im2col(input) + bias; col is scratch of
// col_rows() x col_cols() that keeps im2col(input) for the backward pass.
template <typename T>
void ConvForward(const ConvShape& shape, const T* input, const T* weights, const T* bias, T* col, T* output,
                 const ParallelOptions& parallel = {.num_threads = 1, .grain = 0});

// From d_output (the loss's gradient w.r.t. output) and the col of the forward pass: d_weights and
// d_bias (overwritten), and d_input (overwritten; skipped when null). d_col is scratch of col's size.
template <typename T>
void ConvBackward(const ConvShape& shape, const T* col, const T* weights, const T* d_output, T* d_weights, T* d_bias,
                  T* d_input, T* d_col, const ParallelOptions& parallel = {.num_threads = 1, .grain = 0});

}  // namespace handpose
