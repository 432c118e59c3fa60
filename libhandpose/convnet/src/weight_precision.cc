#include "handpose/convnet/weight_precision.h"

#include "handpose/core/error.h"

namespace handpose {

std::string WeightPrecisionName(WeightPrecision precision) {
  switch (precision) {
    case WeightPrecision::kFloat32:
      return "fp32";
    case WeightPrecision::kBfloat16:
      return "bf16";
    case WeightPrecision::kInt8:
      return "int8";
  }
  return "unknown";
}

WeightPrecision ParseWeightPrecision(std::string_view name) {
  for (const WeightPrecision precision : kWeightPrecisions) {
    if (name == WeightPrecisionName(precision)) return precision;
  }
  CheckInput(false, "weight precision", "'" + std::string(name) + "' is not one of fp32, bf16, int8");
  return WeightPrecision::kFloat32;
}

}  // namespace handpose
