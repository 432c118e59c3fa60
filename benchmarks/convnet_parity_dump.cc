// convnet_parity_dump: what scripts/convnet_pytorch_peer.py compares PyTorch against. Two modes:
//   convnet_parity_dump --out DIR [--arch paper|paper-head|small|small-head] [--batch N] [--seed S]
//     writes DIR/model.bin (seeded weights, the convnet model format), DIR/input_<b>.f32 (bank b's
//     batch of inputs), DIR/targets.f32, and our results for them: DIR/outputs.f32 (the heat maps),
//     DIR/gradients.f32 (dL/dw of the L2 loss for every tensor, DescribeParameters order, one after
//     another) and DIR/manifest.json (batch, loss, sizes). Raw little-endian float32, batch-major.
//   convnet_parity_dump --time [--arch paper] [--threads 2] [--repeats N]
//     prints JSON timings of our batch-1 inference (fp32, bf16 and int8 FC weights, median ms) and of
//     training steps at batch 64 (forward, backward, SGD with momentum; images/s of the median step).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "handpose/convnet/convnet_model_file.h"
#include "handpose/convnet/inference_engine.h"
#include "handpose/convnet/l2_loss.h"
#include "handpose/convnet/make_convnet_model.h"
#include "handpose/convnet/network_pass.h"
#include "handpose/convnet/sgd_momentum.h"
#include "handpose/convnet/weight_precision.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/random.h"

namespace handpose {
namespace {

struct Arguments {
  std::string out, arch = "paper";
  int batch = 4, threads = 0, repeats = 20;
  std::uint64_t seed = 1;
  bool time = false;
};

Arguments Parse(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw Error(flag + " needs a value");
      return argv[++i];
    };
    if (flag == "--out") a.out = value();
    else if (flag == "--arch") a.arch = value();
    else if (flag == "--batch") a.batch = std::stoi(value());
    else if (flag == "--seed") a.seed = std::stoull(value());
    else if (flag == "--threads") a.threads = std::stoi(value());
    else if (flag == "--repeats") a.repeats = std::stoi(value());
    else if (flag == "--time") a.time = true;
    else throw Error("unknown option " + flag + " (see the header of convnet_parity_dump.cc)");
  }
  CheckInput(a.time || !a.out.empty(), "convnet_parity_dump", "needs --out DIR or --time");
  CheckInput(a.batch >= 1 && a.repeats >= 1, "convnet_parity_dump", "--batch and --repeats must be >= 1");
  return a;
}

// Bank b's batch of inputs: standard normal, like local-contrast-normalised crops.
std::vector<std::vector<float>> RandomInputs(const NetworkArchitecture& arch, int batch, std::uint64_t seed) {
  std::vector<std::vector<float>> inputs;
  for (std::size_t b = 0; b < arch.banks.size(); ++b) {
    Rng rng(seed, 100 + b);
    std::vector<float> values(static_cast<std::size_t>(batch) * arch.banks[b].input_size * arch.banks[b].input_size);
    for (float& v : values) v = static_cast<float>(rng.Normal());
    inputs.push_back(std::move(values));
  }
  return inputs;
}

std::vector<const float*> Pointers(const std::vector<std::vector<float>>& inputs) {
  std::vector<const float*> pointers;
  for (const auto& input : inputs) pointers.push_back(input.data());
  return pointers;
}

void WriteFloats(const std::filesystem::path& path, const float* values, std::size_t count) {
  WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(values), count * sizeof(float)));
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

void Dump(const Arguments& a) {
  ConvNetModel model = MakeUntrainedConvNetModel(ArchitectureByName(a.arch), ArchitectureByName(a.arch).heatmaps);
  model.parameters = InitializeParameters<float>(model.architecture, a.seed);
  const NetworkArchitecture& arch = model.architecture;
  const std::filesystem::path out = a.out;
  WriteConvNetFile(out / "model.bin", model);
  const auto inputs = RandomInputs(arch, a.batch, a.seed);
  for (std::size_t b = 0; b < inputs.size(); ++b) {
    WriteFloats(out / ("input_" + std::to_string(b) + ".f32"), inputs[b].data(), inputs[b].size());
  }
  const std::size_t outputs = static_cast<std::size_t>(a.batch * arch.OutputSize());
  std::vector<float> targets(outputs), d_output(outputs);
  Rng rng(a.seed, 7);
  for (float& t : targets) t = static_cast<float>(rng.Uniform());
  WriteFloats(out / "targets.f32", targets.data(), targets.size());
  NetworkPass<float> pass(arch, a.batch);
  ParallelOptions parallel;
  parallel.num_threads = a.threads;
  const float* y = pass.Forward(model.parameters, Pointers(inputs), parallel);
  WriteFloats(out / "outputs.f32", y, outputs);
  const double loss = L2Loss<float>(static_cast<std::int64_t>(outputs), y, targets.data(), d_output.data());
  NetworkParameters<float> gradients = ZeroParameters<float>(arch);
  pass.Backward(model.parameters, d_output.data(), gradients, parallel);
  std::vector<float> all;
  for (const auto& tensor : gradients.tensors) all.insert(all.end(), tensor.begin(), tensor.end());
  WriteFloats(out / "gradients.f32", all.data(), all.size());
  nlohmann::json banks = nlohmann::json::array();
  for (const BankArchitecture& bank : arch.banks) banks.push_back(bank.input_size);
  const nlohmann::json manifest = {{"arch", a.arch}, {"batch", a.batch}, {"loss", loss},
                                   {"bank_inputs", banks}, {"outputs", arch.OutputSize()}};
  WriteFileAtomically(out / "manifest.json", manifest.dump(2) + "\n");
  std::printf("%s\n", manifest.dump().c_str());
}

void Time(const Arguments& a) {
  const NetworkArchitecture arch = ArchitectureByName(a.arch);
  const NetworkParameters<float> initial = InitializeParameters<float>(arch, a.seed);
  ParallelOptions parallel;
  parallel.num_threads = a.threads;
  nlohmann::json result = {{"arch", a.arch}, {"threads", ResolveThreadCount(a.threads)}};
  const auto single = RandomInputs(arch, 1, a.seed);
  for (const WeightPrecision precision : kWeightPrecisions) {
    InferenceOptions options;
    options.fc_precision = precision;
    options.parallel = parallel;
    InferenceEngine engine(arch, initial, options);
    std::vector<double> ms;
    for (int r = 0; r < a.repeats + 3; ++r) {
      const auto start = std::chrono::steady_clock::now();
      const std::span<const float> maps = engine.Run(Pointers(single));
      const double elapsed = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      if (maps.empty()) throw Error("no output");
      if (r >= 3) ms.push_back(elapsed);  // the first runs warm the caches
    }
    result["inference_" + WeightPrecisionName(precision) + "_ms"] = Median(ms);
  }
  constexpr int kTrainingBatch = 64;
  NetworkParameters<float> parameters = initial, velocity = ZeroParameters<float>(arch),
                           gradients = ZeroParameters<float>(arch);
  NetworkPass<float> pass(arch, kTrainingBatch);
  const auto inputs = RandomInputs(arch, kTrainingBatch, a.seed);
  const std::size_t outputs = static_cast<std::size_t>(kTrainingBatch * arch.OutputSize());
  std::vector<float> targets(outputs, 0.1f), d_output(outputs);
  const std::vector<ParameterInfo> infos = DescribeParameters(arch);
  std::vector<double> seconds;
  const int steps = std::max(3, a.repeats / 4);
  for (int s = 0; s < steps + 1; ++s) {
    const auto start = std::chrono::steady_clock::now();
    const float* y = pass.Forward(parameters, Pointers(inputs), parallel);
    L2Loss<float>(static_cast<std::int64_t>(outputs), y, targets.data(), d_output.data());
    pass.Backward(parameters, d_output.data(), gradients, parallel);
    SgdMomentumStep(SgdOptions(), infos, gradients, velocity, parameters, parallel);
    if (s >= 1) seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  result["training_images_per_s"] = kTrainingBatch / Median(seconds);
  result["training_step_ms"] = 1000 * Median(seconds);
  std::printf("%s\n", result.dump().c_str());
}

}  // namespace
}  // namespace handpose

int main(int argc, char** argv) {
  try {
    const handpose::Arguments arguments = handpose::Parse(argc, argv);
    if (arguments.time) {
      handpose::Time(arguments);
    } else {
      handpose::Dump(arguments);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "convnet_parity_dump: error: %s\n", e.what());
    return 1;
  }
}
