#include "handpose/convnet/fully_connected.h"

#include <vector>

#include "handpose/convnet/gemm.h"

namespace handpose {

template <typename T>
void FullyConnectedForward(int batch, std::int64_t inputs, std::int64_t outputs, const T* x, const T* weights,
                           const T* bias, T* y, const ParallelOptions& parallel) {
  // y^T (out x batch) = W (out x in) * x^T (in x batch): this way round the weights, by far the larger
  // operand, are read in place (as y = x W^T they would be transposed into panels, which costs
  // about as much as the product at batch 64); then y = (y^T)^T + b.
  thread_local std::vector<T> transposed;
  transposed.resize(static_cast<std::size_t>(outputs * batch));
  Gemm<T>(outputs, batch, inputs, RowMajor(weights, inputs), Transposed(x, inputs), false, transposed.data(), batch,
          parallel);
  for (int b = 0; b < batch; ++b) {
    T* row = y + b * outputs;
    for (std::int64_t o = 0; o < outputs; ++o) row[o] = transposed[static_cast<std::size_t>(o * batch + b)] + bias[o];
  }
}

template <typename T>
void FullyConnectedBackward(int batch, std::int64_t inputs, std::int64_t outputs, const T* x, const T* weights,
                            const T* d_y, T* d_weights, T* d_bias, T* d_x, const ParallelOptions& parallel) {
  // d_weights (out x in) = d_y^T (out x batch) * x (batch x in).
  Gemm<T>(outputs, inputs, batch, Transposed(d_y, outputs), RowMajor(x, inputs), false, d_weights, inputs, parallel);
  for (std::int64_t o = 0; o < outputs; ++o) {
    T sum = 0;
    for (int b = 0; b < batch; ++b) sum += d_y[b * outputs + o];
    d_bias[o] = sum;
  }
  // d_x (batch x in) = d_y (batch x out) * W (out x in).
  if (d_x != nullptr) {
    Gemm<T>(batch, inputs, outputs, RowMajor(d_y, outputs), RowMajor(weights, inputs), false, d_x, inputs, parallel);
  }
}

template void FullyConnectedForward<float>(int, std::int64_t, std::int64_t, const float*, const float*, const float*,
                                           float*, const ParallelOptions&);
template void FullyConnectedForward<double>(int, std::int64_t, std::int64_t, const double*, const double*,
                                            const double*, double*, const ParallelOptions&);
template void FullyConnectedBackward<float>(int, std::int64_t, std::int64_t, const float*, const float*, const float*,
                                            float*, float*, float*, const ParallelOptions&);
template void FullyConnectedBackward<double>(int, std::int64_t, std::int64_t, const double*, const double*,
                                             const double*, double*, double*, double*, const ParallelOptions&);

}  // namespace handpose
