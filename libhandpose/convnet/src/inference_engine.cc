#include "handpose/convnet/inference_engine.h"

#include <algorithm>

#include "handpose/convnet/bfloat16.h"
#include "handpose/convnet/matrix_vector.h"
#include "handpose/convnet/max_pool.h"
#include "handpose/convnet/relu.h"
#include "handpose/core/error.h"

namespace handpose {

void InferenceOptions::Check() const { parallel.Check(); }

InferenceEngine::InferenceEngine(const NetworkArchitecture& arch, const NetworkParameters<float>& parameters,
                                 const InferenceOptions& options)
    : arch_(arch), options_(options) {
  options_.Check();
  const std::vector<ParameterInfo> infos = DescribeParameters(arch_);
  CheckInput(parameters.tensors.size() == infos.size(), "InferenceEngine",
             "the parameters do not match the architecture");
  for (std::size_t t = 0; t < infos.size(); ++t) {
    CheckInput(static_cast<std::int64_t>(parameters.tensors[t].size()) == infos[t].size, "InferenceEngine",
               infos[t].name + " has the wrong size");
  }
  std::size_t tensor = 0;
  for (const BankArchitecture& bank_arch : arch_.banks) {
    std::vector<Stage> stages;
    int channels = 1, side = bank_arch.input_size;
    for (const ConvStage& stage_arch : bank_arch.stages) {
      Stage stage;
      stage.shape = {channels, side, stage_arch.feature_maps, stage_arch.filter_size};
      stage.pool = stage_arch.pool_size;
      stage.weights = parameters.tensors[tensor++];
      stage.bias = parameters.tensors[tensor++];
      stage.col.resize(static_cast<std::size_t>(stage.shape.col_rows() * stage.shape.col_cols()));
      stage.conv.resize(static_cast<std::size_t>(stage_arch.feature_maps * stage.shape.col_cols()));
      side = stage.shape.out_side() / stage.pool;
      stage.pooled.resize(static_cast<std::size_t>(stage_arch.feature_maps) * side * side);
      stage.argmax.resize(stage.pooled.size());
      channels = stage_arch.feature_maps;
      stages.push_back(std::move(stage));
    }
    banks_.push_back(std::move(stages));
  }
  concat_.resize(static_cast<std::size_t>(arch_.ConcatenatedSize()));
  std::int64_t inputs = arch_.ConcatenatedSize();
  for (int outputs : arch_.fc_sizes) {
    FcLayer layer;
    layer.inputs = inputs;
    layer.outputs = outputs;
    const std::vector<float>& weights = parameters.tensors[tensor++];
    switch (options_.fc_precision) {
      case WeightPrecision::kFloat32:
        layer.weights = weights;
        break;
      case WeightPrecision::kBfloat16:
        layer.weights_bf16.resize(weights.size());
        std::transform(weights.begin(), weights.end(), layer.weights_bf16.begin(), FloatToBfloat16);
        break;
      case WeightPrecision::kInt8:
        layer.weights_int8 = QuantizeRowsToInt8(outputs, inputs, weights);
        break;
    }
    layer.bias = parameters.tensors[tensor++];
    layer.output.resize(static_cast<std::size_t>(outputs));
    fc_.push_back(std::move(layer));
    inputs = outputs;
  }
  if (arch_.has_head()) {
    head_tensors_.assign(parameters.tensors.begin() + static_cast<std::ptrdiff_t>(tensor), parameters.tensors.end());
    head_ = std::make_unique<ConvHead<float>>(arch_, 1);
  }
}

std::span<const float> InferenceEngine::Run(std::span<const float* const> inputs) {
  CheckInput(inputs.size() == banks_.size(), "InferenceEngine", "needs one input per bank");
  float* concat = concat_.data();
  for (std::size_t b = 0; b < banks_.size(); ++b) {
    const float* input = inputs[b];
    for (Stage& stage : banks_[b]) {
      ConvForward(stage.shape, input, stage.weights.data(), stage.bias.data(), stage.col.data(), stage.conv.data(),
                  options_.parallel);
      ReluForward(static_cast<std::int64_t>(stage.conv.size()), stage.conv.data(), stage.conv.data());
      if (stage.pool == 1) {
        input = stage.conv.data();
        continue;
      }
      MaxPoolForward(stage.shape.out_channels, stage.shape.out_side(), stage.pool, stage.conv.data(),
                     stage.pooled.data(), stage.argmax.data());
      input = stage.pooled.data();
    }
    const std::size_t size = banks_[b].back().pooled.size();
    std::copy(input, input + size, concat);
    concat += size;
  }
  const float* x = concat_.data();
  for (std::size_t l = 0; l < fc_.size(); ++l) {
    FcLayer& layer = fc_[l];
    const bool relu = l + 1 < fc_.size();
    switch (options_.fc_precision) {
      case WeightPrecision::kFloat32:
        MatrixVector(layer.outputs, layer.inputs, layer.weights.data(), x, layer.bias.data(), relu,
                     layer.output.data(), options_.parallel);
        break;
      case WeightPrecision::kBfloat16:
        MatrixVector(layer.outputs, layer.inputs, layer.weights_bf16.data(), x, layer.bias.data(), relu,
                     layer.output.data(), options_.parallel);
        break;
      case WeightPrecision::kInt8:
        MatrixVector(layer.weights_int8, x, layer.bias.data(), relu, layer.output.data(), options_.parallel);
        break;
    }
    x = layer.output.data();
  }
  if (head_) head_->Forward(head_tensors_, concat_.data(), fc_.back().output.data(), options_.parallel);
  return {fc_.back().output.data(), fc_.back().output.size()};
}

}  // namespace handpose
