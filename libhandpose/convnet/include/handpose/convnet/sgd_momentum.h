// Stochastic gradient descent with momentum and L2 weight decay, the paper's Eq. 3:
//   dw_i = g dw_{i-1} - l (e w_i + dL/dw_i),   w_{i+1} = w_i + dw_i,
// with learning rate l = 0.2, momentum g = 0.9 and L2 factor e = 0.0005 (section 5.1). The paper
// prints the gradient term as "e w_i - dL/dw_i"; taken literally that climbs the loss, so the sign is
// read as the gradient-descent one (Torch7's optim.sgd computes exactly the update above, with its
// weightDecay added to the gradient before the momentum). Weight decay applies to weights, not to
// biases. dL/dw is the gradient of the batch loss (l2_loss.h: a mean over the batch).
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "handpose/convnet/network_parameters.h"
#include "handpose/core/parallel_for.h"

namespace handpose {

struct SgdOptions {
  // l: step size.
  double learning_rate = 0.2;
  // g: fraction of the previous update kept, in [0, 1).
  double momentum = 0.9;
  // e: L2 penalty factor on the weights (not the biases), >= 0.
  double weight_decay = 0.0005;

  void Check() const;
  nlohmann::json ToJson() const;
};

// One update of parameters (and of velocity, the dw of the previous step; zero-sized tensors are
// taken as zero and allocated) from gradients. infos says which tensors are biases. Element-wise, so
// independent of the thread count.
template <typename T>
void SgdMomentumStep(const SgdOptions& options, const std::vector<ParameterInfo>& infos,
                     const NetworkParameters<T>& gradients, NetworkParameters<T>& velocity,
                     NetworkParameters<T>& parameters, const ParallelOptions& parallel = {});

}  // namespace handpose
