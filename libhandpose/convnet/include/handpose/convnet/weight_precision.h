// How the fully connected weights are stored for batch-1 inference, where streaming them from memory
// is the cost (matrix_vector.h): fp32 (exact), bfloat16 (half the bytes) or int8 with one scale per
// row (a quarter of the bytes). Convolutions always run in fp32. Accuracy costs in docs/results.md,
// "ConvNet".
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace handpose {

enum class WeightPrecision { kFloat32, kBfloat16, kInt8 };

// Every precision, widest first (the order the benchmarks number them in).
inline constexpr std::array<WeightPrecision, 3> kWeightPrecisions = {WeightPrecision::kFloat32, WeightPrecision::kBfloat16,
                                                                     WeightPrecision::kInt8};

// "fp32", "bf16", "int8": the names the tools take and the reports write.
std::string WeightPrecisionName(WeightPrecision precision);

// The inverse of WeightPrecisionName; throws Error naming the accepted values for anything else.
WeightPrecision ParseWeightPrecision(std::string_view name);

}  // namespace handpose
