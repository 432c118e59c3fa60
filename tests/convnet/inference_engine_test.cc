#include "handpose/convnet/inference_engine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "gradient_check.h"
#include "handpose/convnet/bfloat16.h"
#include "handpose/convnet/int8_rows.h"
#include "handpose/convnet/matrix_vector.h"
#include "handpose/convnet/network_pass.h"
#include "handpose/convnet/weight_precision.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

using testing::RandomVector;

TEST(Bfloat16, RoundsToNearestEven) {
  EXPECT_EQ(FloatToBfloat16(1.0f), 0x3F80);
  EXPECT_EQ(Bfloat16ToFloat(0x3F80), 1.0f);
  EXPECT_EQ(Bfloat16ToFloat(FloatToBfloat16(-2.5f)), -2.5f);
  // 1 + 2^-8 lies halfway between 1 and 1 + 2^-7: to even (1). Just above halfway: up.
  EXPECT_EQ(Bfloat16ToFloat(FloatToBfloat16(1.0f + 0x1p-8f)), 1.0f);
  EXPECT_EQ(Bfloat16ToFloat(FloatToBfloat16(1.0f + 0x1p-8f + 0x1p-20f)), 1.0f + 0x1p-7f);
  EXPECT_TRUE(std::isnan(Bfloat16ToFloat(FloatToBfloat16(std::nanf("")))));
  EXPECT_TRUE(std::isinf(Bfloat16ToFloat(FloatToBfloat16(INFINITY))));
  for (float v : {0.1f, -3.7f, 1234.5f}) EXPECT_NEAR(Bfloat16ToFloat(FloatToBfloat16(v)), v, std::abs(v) * 0x1p-8f);
}

TEST(MatrixVector, MatchesTheDefinitionForFloatAndBfloat16) {
  for (const auto& [rows, cols] : {std::pair<int, int>{1, 1}, {7, 15}, {70, 33}, {130, 200}}) {
    const std::vector<double> w = RandomVector(static_cast<std::size_t>(rows * cols), 1);
    const std::vector<double> xd = RandomVector(static_cast<std::size_t>(cols), 2),
                              bd = RandomVector(static_cast<std::size_t>(rows), 3);
    const std::vector<float> wf(w.begin(), w.end()), x(xd.begin(), xd.end()), b(bd.begin(), bd.end());
    std::vector<std::uint16_t> w16(wf.size());
    for (std::size_t i = 0; i < wf.size(); ++i) w16[i] = FloatToBfloat16(wf[i]);
    std::vector<float> y(static_cast<std::size_t>(rows)), y16(y.size()), y_relu(y.size());
    MatrixVector(rows, cols, wf.data(), x.data(), b.data(), false, y.data());
    MatrixVector(rows, cols, w16.data(), x.data(), b.data(), false, y16.data());
    MatrixVector(rows, cols, wf.data(), x.data(), b.data(), true, y_relu.data());
    for (int r = 0; r < rows; ++r) {
      double expected = b[r], expected16 = b[r];
      for (int c = 0; c < cols; ++c) {
        expected += static_cast<double>(wf[r * cols + c]) * x[c];
        expected16 += static_cast<double>(Bfloat16ToFloat(w16[r * cols + c])) * x[c];
      }
      EXPECT_NEAR(y[r], expected, 1e-5 * cols);
      EXPECT_NEAR(y16[r], expected16, 1e-5 * cols);
      EXPECT_EQ(y_relu[r], std::max(y[r], 0.0f));
    }
  }
}

TEST(Int8Rows, EachWeightIsWithinHalfAStepOfItsRowsScale) {
  const std::vector<float> weights = {0.5f, -1.27f, 0.01f, 0.0f,  // largest |w| 1.27: step 0.01
                                      0.0f, 0.0f,   0.0f,  0.0f,  // a row of zeros
                                      3.0f, 2.9f,   -1.0f, 1e-4f};
  const Int8Rows q = QuantizeRowsToInt8(3, 4, weights);
  ASSERT_EQ(q.values.size(), 12u);
  EXPECT_FLOAT_EQ(q.scales[0], 0.01f);
  EXPECT_EQ(q.values[1], -127);
  EXPECT_EQ(q.values[0], 50);
  EXPECT_EQ(q.values[2], 1);
  EXPECT_EQ(q.scales[1], 0.0f);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(q.Dequantized(1, c), 0.0f);
  EXPECT_EQ(q.values[8], 127);
  EXPECT_EQ(q.values[11], 0);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) EXPECT_LE(std::abs(q.Dequantized(r, c) - weights[r * 4 + c]), q.scales[r] / 2 * 1.0001f);
  }
  std::vector<float> with_nan = weights;
  with_nan[5] = std::nanf("");
  EXPECT_THROW(QuantizeRowsToInt8(3, 4, with_nan), Error);
  EXPECT_THROW(QuantizeRowsToInt8(3, 5, weights), Error);
}

TEST(MatrixVector, Int8RowsMatchTheDefinitionOfTheirDequantizedWeights) {
  for (const auto& [rows, cols] : {std::pair<int, int>{1, 1}, {7, 15}, {70, 33}, {130, 200}, {5, 4536}}) {
    const std::vector<double> w = RandomVector(static_cast<std::size_t>(rows * cols), 4);
    const std::vector<double> xd = RandomVector(static_cast<std::size_t>(cols), 5),
                              bd = RandomVector(static_cast<std::size_t>(rows), 6);
    const std::vector<float> wf(w.begin(), w.end()), x(xd.begin(), xd.end()), b(bd.begin(), bd.end());
    const Int8Rows q = QuantizeRowsToInt8(rows, cols, wf);
    std::vector<float> y(static_cast<std::size_t>(rows)), y_relu(y.size());
    MatrixVector(q, x.data(), b.data(), false, y.data());
    MatrixVector(q, x.data(), b.data(), true, y_relu.data(), {.num_threads = 2, .grain = 0});
    for (int r = 0; r < rows; ++r) {
      double expected = b[r], exact = b[r];
      for (int c = 0; c < cols; ++c) {
        expected += static_cast<double>(q.Dequantized(r, c)) * x[c];
        exact += static_cast<double>(wf[r * cols + c]) * x[c];
      }
      EXPECT_NEAR(y[r], expected, 1e-5 * cols);
      EXPECT_EQ(y_relu[r], std::max(y[r], 0.0f));
      // The quantization error itself: each weight off by at most half a step.
      EXPECT_NEAR(y[r], exact, q.scales[r] / 2 * cols + 1e-5 * cols);
    }
  }
}

TEST(MatrixVector, EveryPrecisionGivesTheSameBitsForAnyThreadCount) {
  // 300 rows: several 64-row tasks, so two threads split the rows between them.
  const int rows = 300, cols = 777;
  const std::vector<double> w = RandomVector(static_cast<std::size_t>(rows * cols), 7);
  const std::vector<double> xd = RandomVector(static_cast<std::size_t>(cols), 8);
  const std::vector<float> wf(w.begin(), w.end()), x(xd.begin(), xd.end()), b(static_cast<std::size_t>(rows), 0.5f);
  std::vector<std::uint16_t> w16(wf.size());
  for (std::size_t i = 0; i < wf.size(); ++i) w16[i] = FloatToBfloat16(wf[i]);
  const Int8Rows q = QuantizeRowsToInt8(rows, cols, wf);
  const auto products = [&](int threads) {
    const ParallelOptions parallel{.num_threads = threads, .grain = 0};
    std::vector<float> y(3 * static_cast<std::size_t>(rows));
    MatrixVector(rows, cols, wf.data(), x.data(), b.data(), false, y.data(), parallel);
    MatrixVector(rows, cols, w16.data(), x.data(), b.data(), false, y.data() + rows, parallel);
    MatrixVector(q, x.data(), b.data(), false, y.data() + 2 * rows, parallel);
    return y;
  };
  EXPECT_EQ(products(1), products(2));
}

TEST(WeightPrecision, NamesRoundTripAndUnknownNamesAreErrors) {
  for (const WeightPrecision p : kWeightPrecisions) {
    EXPECT_EQ(ParseWeightPrecision(WeightPrecisionName(p)), p);
  }
  EXPECT_EQ(WeightPrecisionName(WeightPrecision::kInt8), "int8");
  EXPECT_THROW(ParseWeightPrecision("fp16"), Error);
}

class InferenceEngineArchitecture : public ::testing::TestWithParam<bool> {};

TEST_P(InferenceEngineArchitecture, MatchesTheTrainingPassAndBfloat16AndInt8StayClose) {
  const NetworkArchitecture arch = GetParam() ? SmallWithHeadArchitecture() : SmallArchitecture();
  const NetworkParameters<float> parameters = InitializeParameters<float>(arch, 11);
  std::vector<std::vector<float>> inputs;
  std::vector<const float*> pointers;
  for (std::size_t b = 0; b < arch.banks.size(); ++b) {
    const auto values =
        RandomVector(static_cast<std::size_t>(arch.banks[b].input_size * arch.banks[b].input_size), 50 + b, 0, 1);
    inputs.emplace_back(values.begin(), values.end());
  }
  for (const auto& input : inputs) pointers.push_back(input.data());
  NetworkPass<float> pass(arch, 1);
  const float* expected = pass.Forward(parameters, pointers);
  InferenceEngine fp32(arch, parameters);
  InferenceEngine bf16(arch, parameters, {.fc_precision = WeightPrecision::kBfloat16, .parallel = {}});
  const std::vector<float> out(fp32.Run(pointers).begin(), fp32.Run(pointers).end());
  const std::span<const float> out16 = bf16.Run(pointers);
  InferenceEngine int8(arch, parameters, {.fc_precision = WeightPrecision::kInt8, .parallel = {}});
  const std::span<const float> out8 = int8.Run(pointers);
  ASSERT_EQ(out.size(), static_cast<std::size_t>(arch.OutputSize()));
  float max_difference = 0, max_difference8 = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_NEAR(out[i], expected[i], 1e-5);
    max_difference = std::max(max_difference, std::abs(out16[i] - out[i]));
    max_difference8 = std::max(max_difference8, std::abs(out8[i] - out[i]));
  }
  EXPECT_GT(max_difference, 0.0f);  // the weights did change
  EXPECT_LT(max_difference, 0.02f);
  EXPECT_GT(max_difference8, 0.0f);
  EXPECT_LT(max_difference8, 0.04f);
  std::vector<const float*> too_few(1, nullptr);
  EXPECT_THROW(fp32.Run(too_few), Error);
}

INSTANTIATE_TEST_SUITE_P(WithAndWithoutHead, InferenceEngineArchitecture, ::testing::Bool());

TEST(InferenceEngine, PaperArchitectureProducesFourteenHeatMapsOf18x18) {
  // Shapes only: with zero weights the output is the last layer's bias, which tells where each value
  // lands (the one test that builds the full 224 MB network).
  const NetworkArchitecture arch = PaperArchitecture();
  NetworkParameters<float> parameters = ZeroParameters<float>(arch);
  std::vector<float>& last_bias = parameters.tensors.back();
  for (std::size_t i = 0; i < last_bias.size(); ++i) last_bias[i] = static_cast<float>(i);
  std::vector<std::vector<float>> inputs = {std::vector<float>(96 * 96, 0.5f), std::vector<float>(48 * 48, 0.5f),
                                            std::vector<float>(24 * 24, 0.5f)};
  std::vector<const float*> pointers = {inputs[0].data(), inputs[1].data(), inputs[2].data()};
  InferenceEngine engine(arch, parameters, {.fc_precision = WeightPrecision::kBfloat16, .parallel = {}});
  const std::span<const float> out = engine.Run(pointers);
  ASSERT_EQ(out.size(), 14u * 18 * 18);
  EXPECT_EQ(out[4535], 4535.0f);
}

}  // namespace
}  // namespace handpose
