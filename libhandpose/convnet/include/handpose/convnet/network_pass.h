// One forward and backward pass of the multi-resolution network over a batch (training, and the
// gradient checks). It owns the activations of the batch, allocated once for its batch size:
//   bank b: input (batch x 1 x s x s) -> [conv -> ReLU -> max pool] per stage -> flattened;
//   banks concatenated per image (bank 0 first) -> fully connected + ReLU ... -> fully connected,
//   plus, where the architecture has one, the convolutional head's upsampled maps (conv_head.h).
// Tensors are batch-major NCHW. The banks run image by image in parallel (each image's convolutions
// serially); the fully connected layers are batch matrix products split over their outputs. Every sum
// over images is taken in image order, so results do not depend on the thread count. For training,
// SetDropout masks the hidden fully connected activations (dropout.h) until ClearDropout.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "handpose/convnet/conv2d.h"
#include "handpose/convnet/conv_head.h"
#include "handpose/convnet/network_architecture.h"
#include "handpose/convnet/network_parameters.h"
#include "handpose/core/parallel_for.h"
#include "handpose/core/random.h"

namespace handpose {

template <typename T>
class NetworkPass {
 public:
  NetworkPass(const NetworkArchitecture& arch, int batch);

  int batch() const { return batch_; }
  const NetworkArchitecture& architecture() const { return arch_; }

  // inputs[b] holds batch images of bank b's side, image after image. Returns batch x OutputSize()
  // values (the heat maps), valid until the next call.
  const T* Forward(const NetworkParameters<T>& parameters, std::span<const T* const> inputs,
                   const ParallelOptions& parallel = {});
  // Gradients of the loss w.r.t. every parameter (overwritten) from d_output (batch x OutputSize(),
  // the loss's gradient w.r.t. Forward's result), for the inputs of the last Forward.
  void Backward(const NetworkParameters<T>& parameters, const T* d_output, NetworkParameters<T>& gradients,
                const ParallelOptions& parallel = {});
  // Draws new dropout masks (dropout.h) from rng for every hidden fully connected layer; the next
  // Forward applies them and its Backward differentiates through them. rate in [0, 1); 0 clears.
  void SetDropout(double rate, Rng& rng);
  // No dropout from the next Forward on (inference, validation).
  void ClearDropout() { dropout_ = false; }

 private:
  struct Stage {
    ConvShape shape;
    int pool = 1;
    int pooled_side = 1;
    std::int64_t col_size = 0, conv_size = 0, pooled_size = 0;  // per image
    std::size_t weights_index = 0;                              // in NetworkParameters::tensors
    std::vector<T> col, conv, pooled, d_conv, d_pooled, d_weights, d_bias;
    std::vector<std::int32_t> argmax;
  };
  struct Bank {
    std::vector<Stage> stages;
    std::int64_t input_size = 0;  // values of one input image
    std::int64_t concat_offset = 0;
  };

  NetworkArchitecture arch_;
  int batch_ = 0;
  std::vector<Bank> banks_;
  std::int64_t concat_size_ = 0;
  std::size_t fc_index_ = 0;  // tensor index of the first fully connected layer's weights
  std::size_t head_index_ = 0;  // and of the head's first layer's
  std::unique_ptr<ConvHead<T>> head_;  // null: no head
  std::vector<T> concat_, d_concat_;
  std::vector<std::vector<T>> fc_out_, d_fc_;
  std::int64_t max_col_size_ = 0;
  bool dropout_ = false;
  std::vector<std::vector<T>> dropout_masks_;  // one per hidden fully connected layer, batch x size
};

}  // namespace handpose
