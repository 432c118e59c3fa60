#include "handpose/convnet/conv_head.h"

#include "handpose/convnet/fully_connected.h"
#include "handpose/convnet/relu.h"
#include "handpose/core/error.h"

namespace handpose {

template <typename T>
ConvHead<T>::ConvHead(const NetworkArchitecture& arch, int batch)
    : batch_(batch),
      pixels_(arch.HeadSide() * arch.HeadSide()),
      channels_(arch.HeadInputChannels()),
      heatmaps_(arch.heatmaps),
      heatmap_side_(arch.heatmap_size),
      concat_size_(arch.ConcatenatedSize()),
      sizes_(arch.head_sizes),
      axis_(arch.HeadSide(), arch.heatmap_size) {
  CheckInput(arch.has_head(), "ConvHead", "the architecture has no head");
  CheckInput(batch >= 1, "ConvHead", "batch must be >= 1");
  const auto rows = static_cast<std::size_t>(batch) * static_cast<std::size_t>(pixels_);
  input_.resize(rows * static_cast<std::size_t>(channels_));
  d_input_.resize(input_.size());
  for (int size : sizes_) {
    out_.emplace_back(rows * static_cast<std::size_t>(size));
    d_out_.emplace_back(rows * static_cast<std::size_t>(size));
  }
  map_.resize(static_cast<std::size_t>(pixels_));
  d_map_.resize(map_.size());
}

template <typename T>
void ConvHead<T>::Forward(std::span<const std::vector<T>> tensors, const T* concat, T* output,
                          const ParallelOptions& parallel) {
  CheckInput(tensors.size() == 2 * sizes_.size(), "ConvHead", "needs weights and bias for every layer");
  for (int image = 0; image < batch_; ++image) {
    const T* block = concat + image * concat_size_;  // channels x pixels
    T* rows = input_.data() + static_cast<std::int64_t>(image) * pixels_ * channels_;
    for (int c = 0; c < channels_; ++c) {
      for (int p = 0; p < pixels_; ++p) rows[p * channels_ + c] = block[c * pixels_ + p];
    }
  }
  const int rows = batch_ * pixels_;
  const T* x = input_.data();
  std::int64_t in = channels_;
  for (std::size_t l = 0; l < sizes_.size(); ++l) {
    T* y = out_[l].data();
    FullyConnectedForward(rows, in, sizes_[l], x, tensors[2 * l].data(), tensors[2 * l + 1].data(), y, parallel);
    if (l + 1 < sizes_.size()) ReluForward(static_cast<std::int64_t>(rows) * sizes_[l], y, y);
    x = y;
    in = sizes_[l];
  }
  const std::int64_t map_values = static_cast<std::int64_t>(heatmap_side_) * heatmap_side_;
  for (int image = 0; image < batch_; ++image) {
    const T* maps = out_.back().data() + static_cast<std::int64_t>(image) * pixels_ * heatmaps_;
    for (int k = 0; k < heatmaps_; ++k) {
      for (int p = 0; p < pixels_; ++p) map_[static_cast<std::size_t>(p)] = maps[p * heatmaps_ + k];
      UpsampleBilinearAdd(axis_, map_.data(), output + (static_cast<std::int64_t>(image) * heatmaps_ + k) * map_values);
    }
  }
}

template <typename T>
void ConvHead<T>::Backward(std::span<const std::vector<T>> tensors, const T* d_output,
                           std::span<std::vector<T>> gradients, T* d_concat, const ParallelOptions& parallel) {
  CheckInput(tensors.size() == 2 * sizes_.size() && gradients.size() == tensors.size(), "ConvHead",
             "needs weights and bias for every layer");
  const std::int64_t map_values = static_cast<std::int64_t>(heatmap_side_) * heatmap_side_;
  for (int image = 0; image < batch_; ++image) {
    T* d_maps = d_out_.back().data() + static_cast<std::int64_t>(image) * pixels_ * heatmaps_;
    for (int k = 0; k < heatmaps_; ++k) {
      UpsampleBilinearBackward(axis_, d_output + (static_cast<std::int64_t>(image) * heatmaps_ + k) * map_values,
                               d_map_.data());
      for (int p = 0; p < pixels_; ++p) d_maps[p * heatmaps_ + k] = d_map_[static_cast<std::size_t>(p)];
    }
  }
  const int rows = batch_ * pixels_;
  for (std::size_t l = sizes_.size(); l-- > 0;) {
    if (l + 1 < sizes_.size()) {
      ReluBackward(static_cast<std::int64_t>(rows) * sizes_[l], out_[l].data(), d_out_[l].data(), d_out_[l].data());
    }
    const std::int64_t in = l == 0 ? channels_ : sizes_[l - 1];
    const T* x = l == 0 ? input_.data() : out_[l - 1].data();
    T* d_x = l == 0 ? d_input_.data() : d_out_[l - 1].data();
    FullyConnectedBackward(rows, in, sizes_[l], x, tensors[2 * l].data(), d_out_[l].data(), gradients[2 * l].data(),
                           gradients[2 * l + 1].data(), d_x, parallel);
  }
  for (int image = 0; image < batch_; ++image) {
    T* block = d_concat + image * concat_size_;
    const T* rows_of_image = d_input_.data() + static_cast<std::int64_t>(image) * pixels_ * channels_;
    for (int c = 0; c < channels_; ++c) {
      for (int p = 0; p < pixels_; ++p) block[c * pixels_ + p] += rows_of_image[p * channels_ + c];
    }
  }
}

template class ConvHead<float>;
template class ConvHead<double>;

}  // namespace handpose
