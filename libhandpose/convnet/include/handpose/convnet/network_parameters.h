// The learnable tensors of a network, in a fixed order that the training pass, SGD and the model file
// share: for each bank, for each stage, the convolution's weights (maps x in_channels x filter x filter)
// then its bias (maps); then for each fully connected layer its weights (out x in, row-major) then its
// bias (out). Gradients and the momentum of SGD have the same layout.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "handpose/convnet/network_architecture.h"

namespace handpose {

struct ParameterInfo {
  std::string name;         // e.g. "bank0.conv1.weights", "fc0.bias"
  std::int64_t size = 0;    // number of values
  std::int64_t fan_in = 0;  // inputs of one output (initialisation scale)
  bool is_bias = false;     // biases get no weight decay
};

// The tensors of arch, in the order above.
std::vector<ParameterInfo> DescribeParameters(const NetworkArchitecture& arch);

template <typename T>
struct NetworkParameters {
  std::vector<std::vector<T>> tensors;

  std::int64_t TotalSize() const;
  // Every value set to zero (keeps the sizes).
  void SetZero();
};

// Parameters of arch shaped as DescribeParameters says, all zero.
template <typename T>
NetworkParameters<T> ZeroParameters(const NetworkArchitecture& arch);

// Torch7's default initialisation: weights and biases uniform in [-1/sqrt(fan_in), 1/sqrt(fan_in)),
// tensor t drawn from Rng(seed, t), so a seed always gives the same network.
template <typename T>
NetworkParameters<T> InitializeParameters(const NetworkArchitecture& arch, std::uint64_t seed);

}  // namespace handpose
