// Dropout (Srivastava et al. 2014) on the hidden fully connected activations, for training only:
// every activation is kept with probability 1 - rate and then scaled by 1 / (1 - rate), else set to
// zero, so that the expected activation is unchanged and inference needs no rescaling ("inverted"
// dropout). The paper's network has one hidden layer of 4,536 units fed by 7,776 features and trained
// on a few tens of thousands of crops; it fits the training poses far better than unseen ones
// (docs/results.md, "ConvNet"), and dropout is the usual remedy for such a fully connected layer.
//
// The mask is drawn from a caller's generator, so a training run stays a function of its seed.
#pragma once

#include <cstdint>
#include <vector>

#include "handpose/core/random.h"

namespace handpose {

// Fills mask (resized to count) with 0 or 1 / (1 - rate), each entry kept with probability 1 - rate.
// rate in [0, 1); rate 0 gives all ones. Throws Error for a rate outside [0, 1).
template <typename T>
void DrawDropoutMask(double rate, std::int64_t count, Rng& rng, std::vector<T>& mask);

}  // namespace handpose
