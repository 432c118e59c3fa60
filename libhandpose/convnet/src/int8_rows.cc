#include "handpose/convnet/int8_rows.h"

#include <algorithm>
#include <cmath>

#include "handpose/core/error.h"

namespace handpose {

Int8Rows QuantizeRowsToInt8(std::int64_t rows, std::int64_t cols, std::span<const float> weights) {
  CheckInput(rows >= 0 && cols >= 0 && static_cast<std::int64_t>(weights.size()) == rows * cols, "QuantizeRowsToInt8",
             "the weights are not rows x cols");
  Int8Rows quantized;
  quantized.rows = rows;
  quantized.cols = cols;
  quantized.values.resize(weights.size());
  quantized.scales.resize(static_cast<std::size_t>(rows));
  for (std::int64_t r = 0; r < rows; ++r) {
    const std::span<const float> row = weights.subspan(static_cast<std::size_t>(r * cols), static_cast<std::size_t>(cols));
    float largest = 0;
    for (const float w : row) {
      CheckInput(std::isfinite(w), "QuantizeRowsToInt8", "row " + std::to_string(r) + " has a weight that is not finite");
      largest = std::max(largest, std::abs(w));
    }
    const float scale = largest / 127.0f;
    quantized.scales[static_cast<std::size_t>(r)] = scale;
    std::int8_t* out = quantized.values.data() + r * cols;
    for (std::int64_t c = 0; c < cols; ++c) {
      const float q = scale > 0 ? std::nearbyint(row[static_cast<std::size_t>(c)] / scale) : 0.0f;
      out[c] = static_cast<std::int8_t>(std::clamp(q, -127.0f, 127.0f));
    }
  }
  return quantized;
}

}  // namespace handpose
