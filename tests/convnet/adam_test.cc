#include "handpose/convnet/adam.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace handpose
