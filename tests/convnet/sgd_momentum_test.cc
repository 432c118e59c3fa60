#include "handpose/convnet/sgd_momentum.h"

#include <gtest/gtest.h>

#include "handpose/core/error.h"

namespace handpose {
namespace {

TEST(SgdMomentum, FollowsEquation3WithDecayOnWeightsOnly) {
  const std::vector<ParameterInfo> infos = {{"w", 2, 1, false}, {"b", 1, 1, true}};
  NetworkParameters<double> w{{{1.0, -2.0}, {0.5}}}, g{{{0.1, 0.2}, {0.3}}}, v;
  const SgdOptions options;  // l 0.2, g 0.9, e 0.0005
  SgdMomentumStep(options, infos, g, v, w);
  // dw = 0.9 * 0 - 0.2 (0.0005 w + dL/dw).
  EXPECT_DOUBLE_EQ(v.tensors[0][0], -0.2 * (0.0005 * 1.0 + 0.1));
  EXPECT_DOUBLE_EQ(w.tensors[0][0], 1.0 - 0.2 * (0.0005 * 1.0 + 0.1));
  EXPECT_DOUBLE_EQ(v.tensors[1][0], -0.2 * 0.3);  // no decay on the bias
  const double w1 = w.tensors[0][1], v1 = v.tensors[0][1];
  SgdMomentumStep(options, infos, g, v, w);
  EXPECT_DOUBLE_EQ(v.tensors[0][1], 0.9 * v1 - 0.2 * (0.0005 * w1 + 0.2));
  EXPECT_DOUBLE_EQ(w.tensors[0][1], w1 + v.tensors[0][1]);
  SgdOptions bad;
  bad.momentum = 1.0;
  EXPECT_THROW(SgdMomentumStep(bad, infos, g, v, w), Error);
  NetworkParameters<double> short_gradient{{{0.1}, {0.3}}};
  EXPECT_THROW(SgdMomentumStep(options, infos, short_gradient, v, w), Error);
}

}  // namespace
}  // namespace handpose
