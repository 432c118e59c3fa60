// A matrix quantized row by row to int8 for the batch-1 fully connected layers (matrix_vector.h):
// w[r][c] ~ scale[r] * q[r][c], with scale[r] = max_c |w[r][c]| / 127 and q rounded to nearest, so
// each weight is off by at most scale[r] / 2. A quarter of fp32's bytes, half of bfloat16's: the
// layers are bound by memory traffic, so the product runs up to twice as fast as with bfloat16. A row
// of zeros gets scale 0.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace handpose {

struct Int8Rows {
  std::int64_t rows = 0, cols = 0;
  std::vector<std::int8_t> values;  // rows x cols, row-major
  std::vector<float> scales;        // one per row

  float Dequantized(std::int64_t r, std::int64_t c) const {
    return scales[static_cast<std::size_t>(r)] * values[static_cast<std::size_t>(r * cols + c)];
  }
};

// weights: rows x cols, row-major, finite (throws Error otherwise).
Int8Rows QuantizeRowsToInt8(std::int64_t rows, std::int64_t cols, std::span<const float> weights);

}  // namespace handpose
