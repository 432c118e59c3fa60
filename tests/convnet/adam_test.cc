#include "handpose/convnet/adam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "handpose/core/error.h"

namespace handpose {
namespace {

TEST(Adam, FollowsTheBiasCorrectedUpdateWithDecayOnWeightsOnly) {
  const std::vector<ParameterInfo> infos = {{"w", 2, 1, false}, {"b", 1, 1, true}};
  NetworkParameters<double> w{{{1.0, -2.0}, {0.5}}}, g{{{0.1, -0.2}, {0.3}}};
  AdamState<double> state;
  AdamOptions options;
  options.learning_rate = 0.01;
  options.weight_decay = 0.5;
  AdamStep(options, infos, g, state, w);
  EXPECT_EQ(state.steps, 1);
  // Step 1: m_hat = g, v_hat = g^2, so each parameter moves by the rate against its gradient's sign.
  const double g0 = 0.1 + 0.5 * 1.0;  // decay joins the weight's gradient
  EXPECT_NEAR(w.tensors[0][0], 1.0 - 0.01 * g0 / (std::abs(g0) + 1e-8), 1e-12);
  EXPECT_NEAR(w.tensors[1][0], 0.5 - 0.01, 1e-9);  // the bias: no decay, moved by the rate
  EXPECT_NEAR(state.first_moment.tensors[1][0], 0.1 * 0.3, 1e-15);
  EXPECT_NEAR(state.second_moment.tensors[1][0], 0.001 * 0.09, 1e-15);
  // Step 2, by hand for the bias.
  const double m = 0.9 * 0.03 + 0.1 * 0.3, v = 0.999 * 0.00009 + 0.001 * 0.09;
  const double expected = w.tensors[1][0] - 0.01 * (m / (1 - 0.81)) / (std::sqrt(v / (1 - 0.998001)) + 1e-8);
  AdamStep(options, infos, g, state, w);
  EXPECT_NEAR(w.tensors[1][0], expected, 1e-12);
  AdamOptions bad;
  bad.beta2 = 1.0;
  EXPECT_THROW(AdamStep(bad, infos, g, state, w), Error);
  NetworkParameters<double> short_gradient{{{0.1}, {0.3}}};
  EXPECT_THROW(AdamStep(options, infos, short_gradient, state, w), Error);
}

// float goes four at a time where the machine can: each element must still get exactly the bits of
// the update written out one element at a time (in float, in the header's order), whatever the
// tensor's length and however the elements are split between threads.
TEST(Adam, FloatUpdatesGiveTheElementWiseBitsForAnyLengthAndThreadCount) {
  const int length = 1003;  // not a multiple of 4 or 16
  const std::vector<ParameterInfo> infos = {{"w", length, 1, false}};
  std::mt19937 rng(5);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  NetworkParameters<float> start{{std::vector<float>(length)}}, gradient{{std::vector<float>(length)}};
  for (int i = 0; i < length; ++i) {
    start.tensors[0][i] = normal(rng);
    gradient.tensors[0][i] = 0.01f * normal(rng);
  }
  AdamOptions options;
  options.learning_rate = 0.001;
  options.weight_decay = 0.01;
  // Three steps by hand, element by element.
  std::vector<float> w = start.tensors[0], m(length, 0.0f), v(length, 0.0f);
  const float beta1 = 0.9f, beta2 = 0.999f, decay = 0.01f, epsilon = 1e-8f;
  for (int step = 1; step <= 3; ++step) {
    const float rate = static_cast<float>(0.001 / (1 - std::pow(0.9, step)));
    const float root = static_cast<float>(1 / std::sqrt(1 - std::pow(0.999, step)));
    for (int i = 0; i < length; ++i) {
      const float g = gradient.tensors[0][i] + decay * w[i];
      m[i] = beta1 * m[i] + (1 - beta1) * g;
      v[i] = beta2 * v[i] + (1 - beta2) * g * g;
      w[i] -= rate * m[i] / (std::sqrt(v[i]) * root + epsilon);
    }
  }
  for (int threads : {1, 2, 3}) {
    NetworkParameters<float> parameters = start;
    AdamState<float> state;
    ParallelOptions parallel;
    parallel.num_threads = threads;
    parallel.grain = 97;  // blocks that start off the four-float grid
    for (int step = 1; step <= 3; ++step) AdamStep(options, infos, gradient, state, parameters, parallel);
    for (int i = 0; i < length; ++i) {
      ASSERT_EQ(parameters.tensors[0][i], w[i]) << "element " << i << ", " << threads << " threads";
      ASSERT_EQ(state.first_moment.tensors[0][i], m[i]) << "element " << i;
      ASSERT_EQ(state.second_moment.tensors[0][i], v[i]) << "element " << i;
    }
  }
}

}  // namespace
}  // namespace handpose
