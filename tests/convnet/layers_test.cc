#include <gtest/gtest.h>

#include <vector>

#include "gradient_check.h"
#include "handpose/convnet/conv2d.h"
#include "handpose/convnet/fully_connected.h"
#include "handpose/convnet/l2_loss.h"
#include "handpose/convnet/max_pool.h"
#include "handpose/convnet/relu.h"
#include "handpose/convnet/upsample_bilinear.h"

namespace handpose {
namespace {

using testing::Dot;
using testing::MaxRelativeGradientError;
using testing::RandomVector;

TEST(Conv2d, ForwardMatchesTheDefinition) {
  const ConvShape shape{2, 5, 3, 3};
  std::vector<double> input = RandomVector(2 * 25, 1), weights = RandomVector(3 * 2 * 9, 2), bias = RandomVector(3, 3);
  std::vector<double> col(static_cast<std::size_t>(shape.col_rows() * shape.col_cols())), out(3 * 9);
  ConvForward(shape, input.data(), weights.data(), bias.data(), col.data(), out.data());
  for (int o = 0; o < 3; ++o) {
    for (int y = 0; y < 3; ++y) {
      for (int x = 0; x < 3; ++x) {
        double expected = bias[o];
        for (int c = 0; c < 2; ++c) {
          for (int dy = 0; dy < 3; ++dy) {
            for (int dx = 0; dx < 3; ++dx) {
              expected += weights[((o * 2 + c) * 3 + dy) * 3 + dx] * input[(c * 5 + y + dy) * 5 + x + dx];
            }
          }
        }
        EXPECT_NEAR(out[(o * 3 + y) * 3 + x], expected, 1e-12);
      }
    }
  }
}

TEST(Conv2d, BackwardMatchesFiniteDifferences) {
  // 4 x 4 outputs but 20 maps: the scratch must hold the transposed weight gradient.
  const ConvShape shape{3, 6, 20, 3};
  std::vector<double> input = RandomVector(3 * 36, 1),
                      weights = RandomVector(static_cast<std::size_t>(shape.weight_count()), 2),
                      bias = RandomVector(20, 3);
  const std::vector<double> probe = RandomVector(static_cast<std::size_t>(20 * shape.col_cols()), 4);
  std::vector<double> col(static_cast<std::size_t>(shape.col_rows() * shape.col_cols())),
      d_col(static_cast<std::size_t>(shape.backward_scratch_size())), out(probe.size());
  auto loss = [&] {
    ConvForward(shape, input.data(), weights.data(), bias.data(), col.data(), out.data());
    return Dot(out.data(), probe);
  };
  loss();
  std::vector<double> d_weights(weights.size()), d_bias(bias.size()), d_input(input.size());
  ConvBackward(shape, col.data(), weights.data(), probe.data(), d_weights.data(), d_bias.data(), d_input.data(),
               d_col.data());
  // The loss is linear in each value, so the only error of the differences is rounding (~1e-9).
  EXPECT_LT(MaxRelativeGradientError(weights, d_weights, loss), 1e-5);
  EXPECT_LT(MaxRelativeGradientError(bias, d_bias, loss), 1e-5);
  EXPECT_LT(MaxRelativeGradientError(input, d_input, loss), 1e-5);
}

TEST(MaxPool, ForwardPicksMaximaAndBackwardRoutesToThem) {
  // One channel of 4 x 4, pool 2.
  const std::vector<float> input = {1, 5, 2, 0,  //
                                    3, 4, 9, 1,  //
                                    0, 0, 7, 7,  //
                                    8, 0, 6, 7};
  std::vector<float> out(4), d_in(16);
  std::vector<std::int32_t> argmax(4);
  MaxPoolForward(1, 4, 2, input.data(), out.data(), argmax.data());
  EXPECT_EQ(out, (std::vector<float>{5, 9, 8, 7}));
  EXPECT_EQ(argmax, (std::vector<std::int32_t>{1, 6, 12, 10}));  // ties: the first
  const std::vector<float> d_out = {1, 2, 3, 4};
  MaxPoolBackward(1, 4, 2, d_out.data(), argmax.data(), d_in.data());
  std::vector<float> expected(16, 0);
  expected[1] = 1, expected[6] = 2, expected[12] = 3, expected[10] = 4;
  EXPECT_EQ(d_in, expected);
}

TEST(MaxPool, BackwardMatchesFiniteDifferences) {
  std::vector<double> input = RandomVector(2 * 36, 5);
  const std::vector<double> probe = RandomVector(2 * 4, 6);
  std::vector<double> out(probe.size()), d_in(input.size());
  std::vector<std::int32_t> argmax(probe.size());
  auto loss = [&] {
    MaxPoolForward(2, 6, 3, input.data(), out.data(), argmax.data());
    return Dot(out.data(), probe);
  };
  loss();
  MaxPoolBackward(2, 6, 3, probe.data(), argmax.data(), d_in.data());
  EXPECT_LT(MaxRelativeGradientError(input, d_in, loss), 1e-6);
}

TEST(UpsampleBilinear, MatchesPyTorchsSamplingAndItsAdjoint) {
  // 2 -> 4 with align_corners=False: outputs read the input at -0.25 (clamped to 0), 0.25, 0.75, 1.25.
  const BilinearAxis axis(2, 4);
  EXPECT_EQ(axis.first, (std::vector<int>{0, 0, 0, 1}));
  EXPECT_EQ(axis.second, (std::vector<int>{1, 1, 1, 1}));
  EXPECT_EQ(axis.weight, (std::vector<double>{0.0, 0.25, 0.75, 0.25}));
  const std::vector<double> in = {1, 2, 3, 4};  // rows (1, 2), (3, 4)
  std::vector<double> out(16, 1.0);
  UpsampleBilinearAdd(axis, in.data(), out.data());
  EXPECT_DOUBLE_EQ(out[0], 1 + 1.0);                 // (0, 0)
  EXPECT_DOUBLE_EQ(out[1], 1 + 1.25);                // row 0, x 0.25
  EXPECT_DOUBLE_EQ(out[5], 1 + 1.25 + 2 * 0.25);     // y 0.25, x 0.25
  EXPECT_DOUBLE_EQ(out[15], 1 + 4.0);                // clamped to the last pixel
  // <U x, y> = <x, U^T y> for random x, y, on the head's own sides.
  const BilinearAxis head(9, 18);
  const std::vector<double> x = RandomVector(81, 3), y = RandomVector(324, 4);
  std::vector<double> ux(324, 0.0), uty(81);
  UpsampleBilinearAdd(head, x.data(), ux.data());
  UpsampleBilinearBackward(head, y.data(), uty.data());
  EXPECT_NEAR(Dot(ux.data(), y), Dot(x.data(), uty), 1e-12);
}

TEST(Relu, ForwardAndBackward) {
  std::vector<double> x = {-2, -0.5, 0.25, 3};
  std::vector<double> y(4), d(4);
  ReluForward(4, x.data(), y.data());
  EXPECT_EQ(y, (std::vector<double>{0, 0, 0.25, 3}));
  const std::vector<double> d_y = {1, 2, 3, 4};
  ReluBackward(4, y.data(), d_y.data(), d.data());
  EXPECT_EQ(d, (std::vector<double>{0, 0, 3, 4}));
}

TEST(FullyConnected, BackwardMatchesFiniteDifferences) {
  const int batch = 3, in = 11, out = 5;
  std::vector<double> x = RandomVector(batch * in, 1), w = RandomVector(out * in, 2), b = RandomVector(out, 3);
  const std::vector<double> probe = RandomVector(batch * out, 4);
  std::vector<double> y(probe.size());
  auto loss = [&] {
    FullyConnectedForward(batch, in, out, x.data(), w.data(), b.data(), y.data());
    return Dot(y.data(), probe);
  };
  loss();
  EXPECT_NEAR(y[out + 2], b[2] + Dot(x.data() + in, std::vector<double>(w.begin() + 2 * in, w.begin() + 3 * in)),
              1e-12);
  std::vector<double> d_w(w.size()), d_b(b.size()), d_x(x.size());
  FullyConnectedBackward(batch, in, out, x.data(), w.data(), probe.data(), d_w.data(), d_b.data(), d_x.data());
  EXPECT_LT(MaxRelativeGradientError(w, d_w, loss), 1e-6);
  EXPECT_LT(MaxRelativeGradientError(b, d_b, loss), 1e-6);
  EXPECT_LT(MaxRelativeGradientError(x, d_x, loss), 1e-6);
}

TEST(L2Loss, IsTheMeanSquareAndItsGradient) {
  std::vector<double> y = RandomVector(12, 1);
  const std::vector<double> t = RandomVector(12, 2);
  std::vector<double> d(12);
  const double loss = L2Loss<double>(12, y.data(), t.data(), d.data());
  double expected = 0;
  for (int i = 0; i < 12; ++i) expected += (y[i] - t[i]) * (y[i] - t[i]) / 12;
  EXPECT_NEAR(loss, expected, 1e-14);
  EXPECT_LT(MaxRelativeGradientError(y, d, [&] { return L2Loss<double>(12, y.data(), t.data(), nullptr); }), 1e-6);
}

TEST(L2Loss, MaskedCountsOnlyTheMaskedInOutputs) {
  const std::vector<double> y = {1, 2, 3, 4}, t = {0, 0, 0, 10}, mask = {1, 0, 1, 0};
  std::vector<double> d(4, 7);
  EXPECT_DOUBLE_EQ(MaskedL2Loss<double>(4, y.data(), t.data(), mask.data(), d.data()), (1.0 + 9.0) / 2);
  EXPECT_DOUBLE_EQ(d[0], 2.0 * 1 / 2);
  EXPECT_DOUBLE_EQ(d[1], 0.0);
  EXPECT_DOUBLE_EQ(d[2], 2.0 * 3 / 2);
  EXPECT_DOUBLE_EQ(d[3], 0.0);
  const std::vector<double> all = {1, 1, 1, 1}, none = {0, 0, 0, 0};
  EXPECT_DOUBLE_EQ(MaskedL2Loss<double>(4, y.data(), t.data(), all.data(), nullptr),
                   L2Loss<double>(4, y.data(), t.data(), nullptr));
  EXPECT_DOUBLE_EQ(MaskedL2Loss<double>(4, y.data(), t.data(), none.data(), d.data()), 0.0);
  EXPECT_DOUBLE_EQ(d[0], 0.0);
}

}  // namespace
}  // namespace handpose
