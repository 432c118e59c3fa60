// The training loss on heat maps: the mean squared error over every output of the batch,
//   L = 1/N sum_i (y_i - t_i)^2,  N = batch x outputs,
// as Torch7's MSECriterion (the paper's framework) computes it, so that the paper's learning rate of
// 0.2 applies at the same scale. Its gradient is dL/dy_i = 2 (y_i - t_i) / N.
//
// With a mask m (0 or 1 an output), only the masked-in outputs count: L = 1/M sum_i m_i (y_i - t_i)^2,
// M = sum_i m_i, and the others get no gradient. The keypoint refiner's samples train the heat map
// of their centre keypoint alone (convnet/load_crop_dataset.h).
#pragma once

#include <cstdint>

namespace handpose {

// Returns L; writes dL/dy into d_y (of count values) unless it is null. Sums in double.
template <typename T>
double L2Loss(std::int64_t count, const T* y, const T* target, T* d_y) {
  double sum = 0;
  const double scale = 2.0 / static_cast<double>(count);
  for (std::int64_t i = 0; i < count; ++i) {
    const double difference = static_cast<double>(y[i]) - static_cast<double>(target[i]);
    sum += difference * difference;
    if (d_y != nullptr) d_y[i] = static_cast<T>(scale * difference);
  }
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

// The masked loss above (mask of count values, each 0 or 1); 0 when nothing is masked in.
template <typename T>
double MaskedL2Loss(std::int64_t count, const T* y, const T* target, const T* mask, T* d_y) {
  double counted = 0;
  for (std::int64_t i = 0; i < count; ++i) counted += static_cast<double>(mask[i]);
  double sum = 0;
  const double scale = counted > 0 ? 2.0 / counted : 0.0;
  for (std::int64_t i = 0; i < count; ++i) {
    const double difference = static_cast<double>(mask[i]) * (static_cast<double>(y[i]) - static_cast<double>(target[i]));
    sum += difference * difference;
    if (d_y != nullptr) d_y[i] = static_cast<T>(scale * difference);
  }
  return counted > 0 ? sum / counted : 0.0;
}

}  // namespace handpose
