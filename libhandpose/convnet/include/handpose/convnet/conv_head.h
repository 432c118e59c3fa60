// The convolutional head of a network (network_architecture.h, head_sizes; beyond the paper) over a
// batch: the banks' last feature maps, stacked as channels, pass through per-pixel fully connected
// layers (1 x 1 convolutions, ReLU between), and the last layer's S x S map per heat map is upsampled
// bilinearly (upsample_bilinear.h) and added to the fully connected layers' heat maps. A 1 x 1
// convolution over S^2 pixels is a fully connected layer over a batch of S^2 pixel vectors, so the
// head transposes each image's C x S x S block to S^2 x C and reuses fully_connected.h; every sum over
// images and pixels is taken in order, so results do not depend on the thread count. Used by the
// training pass (network_pass.h) and the batch-1 inference engine; buffers are allocated once.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "handpose/convnet/network_architecture.h"
#include "handpose/convnet/upsample_bilinear.h"
#include "handpose/core/parallel_for.h"

namespace handpose {

template <typename T>
class ConvHead {
 public:
  // arch must have a head (has_head()).
  ConvHead(const NetworkArchitecture& arch, int batch);

  // tensors: the head's parameters, weights then bias a layer (DescribeParameters' order). concat:
  // batch x ConcatenatedSize() (the banks' outputs); output: batch x OutputSize(), added to.
  void Forward(std::span<const std::vector<T>> tensors, const T* concat, T* output, const ParallelOptions& parallel);
  // From d_output (batch x OutputSize()), for the last Forward: the head's gradients (overwritten,
  // summed over the batch) and d_concat (batch x ConcatenatedSize()), added to.
  void Backward(std::span<const std::vector<T>> tensors, const T* d_output, std::span<std::vector<T>> gradients,
                T* d_concat, const ParallelOptions& parallel);

 private:
  int batch_ = 0, pixels_ = 0, channels_ = 0, heatmaps_ = 0, heatmap_side_ = 0;
  std::int64_t concat_size_ = 0;
  std::vector<int> sizes_;  // outputs a layer
  BilinearAxis axis_;
  std::vector<T> input_, d_input_;           // batch x pixels x channels
  std::vector<std::vector<T>> out_, d_out_;  // per layer: batch x pixels x size
  std::vector<T> map_, d_map_;               // one S x S map
};

}  // namespace handpose
