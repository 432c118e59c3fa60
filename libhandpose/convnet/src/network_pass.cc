#include "handpose/convnet/network_pass.h"

#include <algorithm>

#include "handpose/convnet/dropout.h"
#include "handpose/convnet/fully_connected.h"
#include "handpose/convnet/max_pool.h"
#include "handpose/convnet/relu.h"
#include "handpose/core/error.h"

namespace handpose {

template <typename T>
NetworkPass<T>::NetworkPass(const NetworkArchitecture& arch, int batch) : arch_(arch), batch_(batch) {
  arch_.Check();
  CheckInput(batch >= 1, "NetworkPass", "batch must be >= 1");
  const auto b = static_cast<std::size_t>(batch);
  std::size_t tensor = 0;
  for (const BankArchitecture& bank_arch : arch_.banks) {
    Bank bank;
    bank.input_size = static_cast<std::int64_t>(bank_arch.input_size) * bank_arch.input_size;
    bank.concat_offset = concat_size_;
    concat_size_ += bank_arch.OutputSize();
    int channels = 1, side = bank_arch.input_size;
    for (const ConvStage& stage_arch : bank_arch.stages) {
      Stage stage;
      stage.shape = {channels, side, stage_arch.feature_maps, stage_arch.filter_size};
      stage.pool = stage_arch.pool_size;
      stage.pooled_side = stage.shape.out_side() / stage.pool;
      stage.col_size = stage.shape.col_rows() * stage.shape.col_cols();
      stage.conv_size = stage_arch.feature_maps * stage.shape.col_cols();
      stage.pooled_size = static_cast<std::int64_t>(stage_arch.feature_maps) * stage.pooled_side * stage.pooled_side;
      stage.weights_index = tensor;
      tensor += 2;
      stage.col.resize(b * static_cast<std::size_t>(stage.col_size));
      stage.conv.resize(b * static_cast<std::size_t>(stage.conv_size));
      stage.d_conv.resize(stage.conv.size());
      stage.pooled.resize(b * static_cast<std::size_t>(stage.pooled_size));
      stage.d_pooled.resize(stage.pooled.size());
      stage.argmax.resize(stage.pooled.size());
      stage.d_weights.resize(b * static_cast<std::size_t>(stage.shape.weight_count()));
      stage.d_bias.resize(b * static_cast<std::size_t>(stage_arch.feature_maps));
      max_col_size_ = std::max(max_col_size_, stage.shape.backward_scratch_size());
      channels = stage_arch.feature_maps;
      side = stage.pooled_side;
      bank.stages.push_back(std::move(stage));
    }
    banks_.push_back(std::move(bank));
  }
  fc_index_ = tensor;
  concat_.resize(b * static_cast<std::size_t>(concat_size_));
  d_concat_.resize(concat_.size());
  for (int size : arch_.fc_sizes) {
    fc_out_.emplace_back(b * static_cast<std::size_t>(size));
    d_fc_.emplace_back(b * static_cast<std::size_t>(size));
  }
  head_index_ = fc_index_ + 2 * arch_.fc_sizes.size();
  if (arch_.has_head()) head_ = std::make_unique<ConvHead<T>>(arch_, batch);
}

template <typename T>
const T* NetworkPass<T>::Forward(const NetworkParameters<T>& parameters, std::span<const T* const> inputs,
                                 const ParallelOptions& parallel) {
  CheckInput(inputs.size() == banks_.size(), "NetworkPass", "needs one input per bank");
  CheckInput(parameters.tensors.size() == DescribeParameters(arch_).size(), "NetworkPass",
             "the parameters do not match the architecture");
  const ParallelOptions serial{.num_threads = 1, .grain = 0};
  ParallelOptions per_task = parallel;
  per_task.grain = 1;
  const auto banks = static_cast<std::int64_t>(banks_.size());
  ParallelFor(
      0, banks * batch_,
      [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t task = begin; task < end; ++task) {
          const auto b = static_cast<std::size_t>(task / batch_);
          const std::int64_t image = task % batch_;
          Bank& bank = banks_[b];
          const T* input = inputs[b] + image * bank.input_size;
          for (Stage& stage : bank.stages) {
            T* conv = stage.conv.data() + image * stage.conv_size;
            ConvForward(stage.shape, input, parameters.tensors[stage.weights_index].data(),
                        parameters.tensors[stage.weights_index + 1].data(), stage.col.data() + image * stage.col_size,
                        conv, serial);
            ReluForward(stage.conv_size, conv, conv);
            T* pooled = stage.pooled.data() + image * stage.pooled_size;
            MaxPoolForward(stage.shape.out_channels, stage.shape.out_side(), stage.pool, conv, pooled,
                           stage.argmax.data() + image * stage.pooled_size);
            input = pooled;
          }
          const Stage& last = bank.stages.back();
          std::copy(input, input + last.pooled_size, concat_.data() + image * concat_size_ + bank.concat_offset);
        }
      },
      per_task);
  std::int64_t in = concat_size_;
  const T* x = concat_.data();
  for (std::size_t l = 0; l < arch_.fc_sizes.size(); ++l) {
    const std::int64_t out = arch_.fc_sizes[l];
    T* y = fc_out_[l].data();
    FullyConnectedForward(batch_, in, out, x, parameters.tensors[fc_index_ + 2 * l].data(),
                          parameters.tensors[fc_index_ + 2 * l + 1].data(), y, parallel);
    if (l + 1 < arch_.fc_sizes.size()) {
      ReluForward(batch_ * out, y, y);
      if (dropout_) {
        const T* mask = dropout_masks_[l].data();
        for (std::int64_t i = 0; i < batch_ * out; ++i) y[i] *= mask[i];
      }
    }
    x = y;
    in = out;
  }
  if (head_) {
    head_->Forward(std::span<const std::vector<T>>(parameters.tensors).subspan(head_index_), concat_.data(),
                   fc_out_.back().data(), parallel);
  }
  return fc_out_.back().data();
}

template <typename T>
void NetworkPass<T>::Backward(const NetworkParameters<T>& parameters, const T* d_output,
                              NetworkParameters<T>& gradients, const ParallelOptions& parallel) {
  if (gradients.tensors.size() != parameters.tensors.size()) gradients = ZeroParameters<T>(arch_);
  const std::size_t layers = arch_.fc_sizes.size();
  std::copy(d_output, d_output + batch_ * arch_.OutputSize(), d_fc_.back().data());
  for (std::size_t l = layers; l-- > 0;) {
    const std::int64_t out = arch_.fc_sizes[l];
    const std::int64_t in = l == 0 ? concat_size_ : arch_.fc_sizes[l - 1];
    if (l + 1 < layers) {
      // y = mask * max(z, 0): y > 0 exactly where both factors are, so the ReLU's rule still applies.
      if (dropout_) {
        const T* mask = dropout_masks_[l].data();
        T* d = d_fc_[l].data();
        for (std::int64_t i = 0; i < batch_ * out; ++i) d[i] *= mask[i];
      }
      ReluBackward(batch_ * out, fc_out_[l].data(), d_fc_[l].data(), d_fc_[l].data());
    }
    const T* x = l == 0 ? concat_.data() : fc_out_[l - 1].data();
    T* d_x = l == 0 ? d_concat_.data() : d_fc_[l - 1].data();
    FullyConnectedBackward(batch_, in, out, x, parameters.tensors[fc_index_ + 2 * l].data(), d_fc_[l].data(),
                           gradients.tensors[fc_index_ + 2 * l].data(), gradients.tensors[fc_index_ + 2 * l + 1].data(),
                           d_x, parallel);
  }
  if (head_) {
    head_->Backward(std::span<const std::vector<T>>(parameters.tensors).subspan(head_index_), d_output,
                    std::span<std::vector<T>>(gradients.tensors).subspan(head_index_), d_concat_.data(), parallel);
  }
  const ParallelOptions serial{.num_threads = 1, .grain = 0};
  ParallelOptions per_task = parallel;
  per_task.grain = 1;
  const auto banks = static_cast<std::int64_t>(banks_.size());
  ParallelFor(
      0, banks * batch_,
      [&](std::int64_t begin, std::int64_t end) {
        thread_local std::vector<T> d_col;
        d_col.resize(static_cast<std::size_t>(max_col_size_));
        for (std::int64_t task = begin; task < end; ++task) {
          const auto b = static_cast<std::size_t>(task / batch_);
          const std::int64_t image = task % batch_;
          Bank& bank = banks_[b];
          Stage& last = bank.stages.back();
          const T* d_concat = d_concat_.data() + image * concat_size_ + bank.concat_offset;
          std::copy(d_concat, d_concat + last.pooled_size, last.d_pooled.data() + image * last.pooled_size);
          for (std::size_t s = bank.stages.size(); s-- > 0;) {
            Stage& stage = bank.stages[s];
            T* d_conv = stage.d_conv.data() + image * stage.conv_size;
            MaxPoolBackward(stage.shape.out_channels, stage.shape.out_side(), stage.pool,
                            stage.d_pooled.data() + image * stage.pooled_size,
                            stage.argmax.data() + image * stage.pooled_size, d_conv);
            ReluBackward(stage.conv_size, stage.conv.data() + image * stage.conv_size, d_conv, d_conv);
            T* d_input = s == 0 ? nullptr : bank.stages[s - 1].d_pooled.data() + image * bank.stages[s - 1].pooled_size;
            ConvBackward(stage.shape, stage.col.data() + image * stage.col_size,
                         parameters.tensors[stage.weights_index].data(), d_conv,
                         stage.d_weights.data() + image * stage.shape.weight_count(),
                         stage.d_bias.data() + image * stage.shape.out_channels, d_input, d_col.data(), serial);
          }
        }
      },
      per_task);
  // Per-image gradients summed in image order.
  for (Bank& bank : banks_) {
    for (Stage& stage : bank.stages) {
      const std::int64_t weights = stage.shape.weight_count(), biases = stage.shape.out_channels;
      T* d_w = gradients.tensors[stage.weights_index].data();
      T* d_b = gradients.tensors[stage.weights_index + 1].data();
      std::copy(stage.d_weights.begin(), stage.d_weights.begin() + weights, d_w);
      std::copy(stage.d_bias.begin(), stage.d_bias.begin() + biases, d_b);
      for (int image = 1; image < batch_; ++image) {
        const T* w = stage.d_weights.data() + image * weights;
        for (std::int64_t i = 0; i < weights; ++i) d_w[i] += w[i];
        const T* bias = stage.d_bias.data() + image * biases;
        for (std::int64_t i = 0; i < biases; ++i) d_b[i] += bias[i];
      }
    }
  }
}

template <typename T>
void NetworkPass<T>::SetDropout(double rate, Rng& rng) {
  dropout_ = false;
  if (rate == 0) return;
  dropout_masks_.resize(arch_.fc_sizes.size() - 1);
  for (std::size_t l = 0; l + 1 < arch_.fc_sizes.size(); ++l) {  // DrawDropoutMask refuses a bad rate
    DrawDropoutMask(rate, static_cast<std::int64_t>(batch_) * arch_.fc_sizes[l], rng, dropout_masks_[l]);
  }
  dropout_ = true;
}

template class NetworkPass<float>;
template class NetworkPass<double>;

}  // namespace handpose
