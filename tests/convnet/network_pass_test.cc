#include "handpose/convnet/network_pass.h"

#include <gtest/gtest.h>

#include <vector>

#include "gradient_check.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

using testing::Dot;
using testing::MaxRelativeGradientError;
using testing::RandomVector;

template <typename T>
std::vector<std::vector<T>> RandomInputs(const NetworkArchitecture& arch, int batch, std::uint64_t seed) {
  std::vector<std::vector<T>> inputs;
  for (std::size_t b = 0; b < arch.banks.size(); ++b) {
    const std::vector<double> values = RandomVector(
        static_cast<std::size_t>(batch * arch.banks[b].input_size * arch.banks[b].input_size), seed + b, 0, 1);
    inputs.emplace_back(values.begin(), values.end());
  }
  return inputs;
}

template <typename T>
std::vector<const T*> Pointers(const std::vector<std::vector<T>>& inputs) {
  std::vector<const T*> pointers;
  for (const auto& input : inputs) pointers.push_back(input.data());
  return pointers;
}

void ExpectGradientMatchesFiniteDifferences(const NetworkArchitecture& arch) {
  const int batch = 2;
  NetworkParameters<double> parameters = InitializeParameters<double>(arch, 3);
  const auto inputs = RandomInputs<double>(arch, batch, 10);
  const std::vector<const double*> pointers = Pointers(inputs);
  const std::vector<double> probe = RandomVector(static_cast<std::size_t>(batch * arch.OutputSize()), 20);
  NetworkPass<double> pass(arch, batch);
  auto loss = [&] { return Dot(pass.Forward(parameters, pointers), probe); };
  loss();
  NetworkParameters<double> gradients;
  pass.Backward(parameters, probe.data(), gradients);
  const std::vector<ParameterInfo> infos = DescribeParameters(arch);
  ASSERT_EQ(gradients.tensors.size(), infos.size());
  for (std::size_t t = 0; t < infos.size(); ++t) {
    EXPECT_LT(MaxRelativeGradientError(parameters.tensors[t], gradients.tensors[t], loss), 1e-5) << infos[t].name;
  }
}

TEST(NetworkPass, WholeSmallNetworkGradientMatchesFiniteDifferences) {
  ExpectGradientMatchesFiniteDifferences(SmallArchitecture());
}

TEST(NetworkPass, GradientThroughTheConvolutionalHeadMatchesFiniteDifferences) {
  const NetworkArchitecture arch = SmallWithHeadArchitecture();
  ASSERT_EQ(DescribeParameters(arch).back().name, "head1.bias");
  ExpectGradientMatchesFiniteDifferences(arch);
}

TEST(NetworkPass, TheHeadAddsItsUpsampledMapsToTheFullyConnectedOutput) {
  // Zero the head's last layer but for one bias: every pixel of that heat map gains it (bilinear
  // upsampling keeps a constant), the other maps are the network's without a head.
  NetworkArchitecture with_head = SmallWithHeadArchitecture();
  NetworkArchitecture without = with_head;
  without.head_sizes.clear();
  const int batch = 2;
  NetworkParameters<double> parameters = InitializeParameters<double>(with_head, 8);
  const std::size_t last = parameters.tensors.size() - 2;
  std::fill(parameters.tensors[last].begin(), parameters.tensors[last].end(), 0.0);
  std::fill(parameters.tensors[last + 1].begin(), parameters.tensors[last + 1].end(), 0.0);
  parameters.tensors[last + 1][1] = 0.25;
  NetworkParameters<double> plain = parameters;
  plain.tensors.resize(DescribeParameters(without).size());
  const auto inputs = RandomInputs<double>(with_head, batch, 12);
  NetworkPass<double> pass(with_head, batch), plain_pass(without, batch);
  const double* y = pass.Forward(parameters, Pointers(inputs));
  const double* expected = plain_pass.Forward(plain, Pointers(inputs));
  const int map = with_head.heatmap_size * with_head.heatmap_size;
  for (int image = 0; image < batch; ++image) {
    for (int k = 0; k < with_head.heatmaps; ++k) {
      for (int p = 0; p < map; ++p) {
        const std::int64_t i = (static_cast<std::int64_t>(image) * with_head.heatmaps + k) * map + p;
        EXPECT_NEAR(y[i], expected[i] + (k == 1 ? 0.25 : 0.0), 1e-12);
      }
    }
  }
}

TEST(NetworkPass, GradientThroughDropoutMatchesFiniteDifferencesAndClearingRestoresTheNetwork) {
  const NetworkArchitecture arch = SmallArchitecture();
  const int batch = 3;
  NetworkParameters<double> parameters = InitializeParameters<double>(arch, 5);
  const auto inputs = RandomInputs<double>(arch, batch, 11);
  const std::vector<const double*> pointers = Pointers(inputs);
  const std::vector<double> probe = RandomVector(static_cast<std::size_t>(batch * arch.OutputSize()), 21);
  NetworkPass<double> pass(arch, batch);
  const std::int64_t outputs = batch * arch.OutputSize();
  const double* y = pass.Forward(parameters, pointers);
  const std::vector<double> whole(y, y + outputs);

  Rng rng(7);
  pass.SetDropout(0.5, rng);  // the masks stay until cleared or redrawn
  auto loss = [&] { return Dot(pass.Forward(parameters, pointers), probe); };
  y = pass.Forward(parameters, pointers);
  EXPECT_NE(std::vector<double>(y, y + outputs), whole);
  NetworkParameters<double> gradients;
  pass.Backward(parameters, probe.data(), gradients);
  const std::vector<ParameterInfo> infos = DescribeParameters(arch);
  for (std::size_t t = 0; t < infos.size(); ++t) {
    EXPECT_LT(MaxRelativeGradientError(parameters.tensors[t], gradients.tensors[t], loss), 1e-5) << infos[t].name;
  }

  pass.ClearDropout();
  y = pass.Forward(parameters, pointers);
  EXPECT_EQ(std::vector<double>(y, y + outputs), whole);
  EXPECT_THROW(pass.SetDropout(1.0, rng), Error);
}

class NetworkPassArchitecture : public ::testing::TestWithParam<bool> {};

TEST_P(NetworkPassArchitecture, FloatAgreesWithDoubleAndIgnoresTheThreadCount) {
  const NetworkArchitecture arch = GetParam() ? SmallWithHeadArchitecture() : SmallArchitecture();
  const int batch = 5;
  const NetworkParameters<double> parameters = InitializeParameters<double>(arch, 4);
  NetworkParameters<float> parameters_float;
  for (const auto& tensor : parameters.tensors) parameters_float.tensors.emplace_back(tensor.begin(), tensor.end());
  const auto inputs = RandomInputs<double>(arch, batch, 30);
  std::vector<std::vector<float>> inputs_float;
  for (const auto& input : inputs) inputs_float.emplace_back(input.begin(), input.end());
  const std::vector<double> probe = RandomVector(static_cast<std::size_t>(batch * arch.OutputSize()), 40);
  const std::vector<float> probe_float(probe.begin(), probe.end());

  NetworkPass<double> pass(arch, batch);
  const double* out = pass.Forward(parameters, Pointers(inputs));
  NetworkParameters<double> gradients;
  pass.Backward(parameters, probe.data(), gradients);

  NetworkParameters<float> gradients_float[2];
  std::vector<float> outputs_float[2];
  for (int run = 0; run < 2; ++run) {
    const ParallelOptions parallel{.num_threads = run == 0 ? 1 : 3, .grain = 0};
    NetworkPass<float> pass_float(arch, batch);
    const float* y = pass_float.Forward(parameters_float, Pointers(inputs_float), parallel);
    outputs_float[run].assign(y, y + batch * arch.OutputSize());
    pass_float.Backward(parameters_float, probe_float.data(), gradients_float[run], parallel);
  }
  EXPECT_EQ(outputs_float[0], outputs_float[1]);
  EXPECT_EQ(gradients_float[0].tensors, gradients_float[1].tensors);
  for (std::int64_t i = 0; i < batch * arch.OutputSize(); ++i) EXPECT_NEAR(outputs_float[0][i], out[i], 1e-5);
  for (std::size_t t = 0; t < gradients.tensors.size(); ++t) {
    for (std::size_t i = 0; i < gradients.tensors[t].size(); ++i) {
      EXPECT_NEAR(gradients_float[0].tensors[t][i], gradients.tensors[t][i], 1e-4);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(WithAndWithoutHead, NetworkPassArchitecture, ::testing::Bool());

TEST(NetworkPass, RejectsMismatchedInputs) {
  const NetworkArchitecture arch = SmallArchitecture();
  NetworkPass<float> pass(arch, 1);
  const NetworkParameters<float> parameters = InitializeParameters<float>(arch, 1);
  std::vector<const float*> too_few(2, nullptr);
  EXPECT_THROW(pass.Forward(parameters, too_few), Error);
  EXPECT_THROW(NetworkPass<float>(arch, 0), Error);
}

}  // namespace
}  // namespace handpose
