// Speed of the ConvNet (paper section 5) with the paper's architecture: batch-1 inference with the
// fully connected weights in fp32, bfloat16 and int8, and training throughput (batch 64: forward,
// backward, and the SGD or the Adam step, the latter alone as well). Peer on this machine (PyTorch
// 1.13 with OpenBLAS, same network): 22.3 ms a frame, 48 training images/s. Figures in
// docs/results.md, "ConvNet". Weights are random (seeded): speed does not
// depend on their values.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "handpose/convnet/adam.h"
#include "handpose/convnet/inference_engine.h"
#include "handpose/convnet/l2_loss.h"
#include "handpose/convnet/network_pass.h"
#include "handpose/convnet/sgd_momentum.h"
#include "handpose/convnet/weight_precision.h"
#include "handpose/core/random.h"

namespace handpose {
namespace {

std::vector<std::vector<float>> RandomInputs(const NetworkArchitecture& arch, int batch, std::uint64_t seed) {
  std::vector<std::vector<float>> inputs;
  for (std::size_t b = 0; b < arch.banks.size(); ++b) {
    Rng rng(seed, b);
    std::vector<float> values(static_cast<std::size_t>(batch * arch.banks[b].input_size * arch.banks[b].input_size));
    for (float& v : values) v = static_cast<float>(rng.Uniform());
    inputs.push_back(std::move(values));
  }
  return inputs;
}

std::vector<const float*> Pointers(const std::vector<std::vector<float>>& inputs) {
  std::vector<const float*> pointers;
  for (const auto& input : inputs) pointers.push_back(input.data());
  return pointers;
}

// The paper network's weights (seeded, 224 MB), made once for all benchmarks; and those of the
// paper's network with the convolutional head (the same first tensors: seeds go by tensor).
const NetworkParameters<float>& PaperParameters() {
  static const NetworkParameters<float> parameters = InitializeParameters<float>(PaperArchitecture(), 1);
  return parameters;
}
const NetworkParameters<float>& PaperWithHeadParameters() {
  static const NetworkParameters<float> parameters = InitializeParameters<float>(PaperWithHeadArchitecture(), 1);
  return parameters;
}

// Batch-1 inference; state.range(0): 0 fp32, 1 bf16, 2 int8 fully connected weights.
void Inference(benchmark::State& state, const NetworkArchitecture& arch, const NetworkParameters<float>& parameters) {
  InferenceOptions options;
  options.fc_precision = kWeightPrecisions.at(static_cast<std::size_t>(state.range(0)));
  InferenceEngine engine(arch, parameters, options);
  const auto inputs = RandomInputs(arch, 1, 2);
  const std::vector<const float*> pointers = Pointers(inputs);
  for (auto _ : state) {
    const std::span<const float> out = engine.Run(pointers);
    benchmark::DoNotOptimize(out.data());
  }
  if (options.fc_precision != WeightPrecision::kFloat32) {
    // Accuracy cost of the narrower weights: the largest output difference from fp32 on this input.
    InferenceEngine reference(arch, parameters);
    const std::vector<float> exact(reference.Run(pointers).begin(), reference.Run(pointers).end());
    const std::span<const float> approximate = engine.Run(pointers);
    double max_difference = 0, max_output = 0;
    for (std::size_t i = 0; i < exact.size(); ++i) {
      max_difference = std::max(max_difference, static_cast<double>(std::abs(approximate[i] - exact[i])));
      max_output = std::max(max_output, static_cast<double>(std::abs(exact[i])));
    }
    state.counters["max_abs_diff"] = max_difference;
    state.counters["max_abs_out"] = max_output;
  }
  state.SetLabel("fc " + WeightPrecisionName(options.fc_precision));
}

void BM_PaperInference(benchmark::State& state) { Inference(state, PaperArchitecture(), PaperParameters()); }
BENCHMARK(BM_PaperInference)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The head's cost: the same network with PaperWithHeadArchitecture()'s 1 x 1 head.
void BM_PaperWithHeadInference(benchmark::State& state) {
  Inference(state, PaperWithHeadArchitecture(), PaperWithHeadParameters());
}
BENCHMARK(BM_PaperWithHeadInference)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// Arg 0: the paper's SGD with momentum; 1: Adam, which trains the networks of docs/results.md,
// "ConvNet".
void BM_PaperTrainingStep(benchmark::State& state) {
  const bool adam = state.range(0) == 1;
  const NetworkArchitecture arch = PaperArchitecture();
  const int batch = 64;
  NetworkParameters<float> parameters = PaperParameters();
  NetworkParameters<float> gradients = ZeroParameters<float>(arch), velocity = ZeroParameters<float>(arch);
  AdamState<float> adam_state;
  const std::vector<ParameterInfo> infos = DescribeParameters(arch);
  NetworkPass<float> pass(arch, batch);
  const auto inputs = RandomInputs(arch, batch, 3);
  const std::vector<const float*> pointers = Pointers(inputs);
  const std::int64_t outputs = batch * arch.OutputSize();
  std::vector<float> targets(static_cast<std::size_t>(outputs), 0.1f), d_output(targets.size());
  const SgdOptions sgd;
  const AdamOptions adam_options;
  for (auto _ : state) {
    const float* y = pass.Forward(parameters, pointers);
    benchmark::DoNotOptimize(L2Loss<float>(outputs, y, targets.data(), d_output.data()));
    pass.Backward(parameters, d_output.data(), gradients);
    if (adam) {
      AdamStep(adam_options, infos, gradients, adam_state, parameters);
    } else {
      SgdMomentumStep(sgd, infos, gradients, velocity, parameters);
    }
  }
  state.SetLabel(adam ? "adam" : "sgd");
  state.counters["images/s"] =
      benchmark::Counter(static_cast<double>(batch), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PaperTrainingStep)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

// The Adam step alone over the paper network's 56 million parameters: memory-bound (it reads the
// gradients and reads and writes the weights and both moments, 1.6 GB a step).
void BM_PaperAdamStep(benchmark::State& state) {
  const NetworkArchitecture arch = PaperArchitecture();
  NetworkParameters<float> parameters = PaperParameters();
  NetworkParameters<float> gradients = parameters;  // any values: the speed does not depend on them
  AdamState<float> adam_state;
  const std::vector<ParameterInfo> infos = DescribeParameters(arch);
  for (auto _ : state) AdamStep(AdamOptions(), infos, gradients, adam_state, parameters);
}
BENCHMARK(BM_PaperAdamStep)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace
}  // namespace handpose

BENCHMARK_MAIN();
