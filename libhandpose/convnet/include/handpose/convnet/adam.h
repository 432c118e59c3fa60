// Adam (Kingma & Ba 2015), offered beside the paper's SGD with momentum (sgd_momentum.h) because the
// paper's network trained with SGD here stops improving long before its training loss reaches the
// validation loss's floor (docs/results.md, "ConvNet"): per parameter, with g the batch gradient plus
// weight_decay * w on weights (L2, as torch.optim.Adam's weight_decay; none on biases),
//   m <- beta1 m + (1 - beta1) g,   v <- beta2 v + (1 - beta2) g^2,
//   w <- w - rate * (m / (1 - beta1^t)) / (sqrt(v / (1 - beta2^t)) + epsilon),
// t the 1-based step count. Element-wise, so independent of the thread count.
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>
#include <vector>

#include "handpose/convnet/network_parameters.h"
#include "handpose/core/parallel_for.h"

namespace handpose {

struct AdamOptions {
  // Step size (the usual default 0.001; 0.0001 suits a network trained before with SGD).
  double learning_rate = 0.0001;
  // Decay of the first and second moment averages, in [0, 1).
  double beta1 = 0.9;
  double beta2 = 0.999;
  // Added to the root of the second moment, > 0.
  double epsilon = 1e-8;
  // L2 factor on the weights (not the biases), >= 0.
  double weight_decay = 0;

  void Check() const;
  nlohmann::json ToJson() const;
};

// The optimiser state: the moment averages (zero-sized tensors are taken as zero and allocated) and
// the steps taken.
template <typename T>
struct AdamState {
  NetworkParameters<T> first_moment;
  NetworkParameters<T> second_moment;
  std::int64_t steps = 0;
};

// One update of parameters and state from gradients; infos says which tensors are biases.
template <typename T>
void AdamStep(const AdamOptions& options, const std::vector<ParameterInfo>& infos, const NetworkParameters<T>& gradients,
              AdamState<T>& state, NetworkParameters<T>& parameters, const ParallelOptions& parallel = {});

}  // namespace handpose
