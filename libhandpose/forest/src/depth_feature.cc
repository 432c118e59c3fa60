#include "handpose/forest/depth_feature.h"

#include <cmath>

#include "handpose/core/error.h"

namespace handpose {
namespace {

// Value number `level` of `levels` values linear in log space between low and high.
double LogSpaced(float low, float high, int levels, int level) {
  const double t = levels > 1 ? static_cast<double>(level) / (levels - 1) : 0.0;
  return std::exp(std::log(low) + t * (std::log(high) - std::log(low)));
}

// One of those values, drawn at random, with a random sign.
float LogSpacedSigned(float low, float high, int levels, Rng& rng) {
  const double magnitude = LogSpaced(low, high, levels, static_cast<int>(rng.UniformIndex(static_cast<std::uint64_t>(levels))));
  return static_cast<float>(rng.Uniform() < 0.5 ? -magnitude : magnitude);
}

}  // namespace

void FeatureSamplingOptions::Check() const {
  CheckInput(min_offset > 0 && max_offset >= min_offset && offset_levels >= 1, "FeatureSamplingOptions",
             "offsets must be positive and ordered, with at least one level");
  CheckInput(min_threshold > 0 && max_threshold >= min_threshold && threshold_levels >= 1, "FeatureSamplingOptions",
             "thresholds must be positive and ordered, with at least one level");
  CheckInput(two_offset_share >= 0 && two_offset_share <= 1, "FeatureSamplingOptions", "two_offset_share must lie in [0, 1]");
}

DepthFeature SampleDepthFeature(const FeatureSamplingOptions& options, Rng& rng) {
  DepthFeature feature;
  feature.kind = rng.Uniform() < options.two_offset_share ? FeatureKind::kTwoOffsets : FeatureKind::kDepthDifference;
  feature.du1 = LogSpacedSigned(options.min_offset, options.max_offset, options.offset_levels, rng);
  feature.dv1 = LogSpacedSigned(options.min_offset, options.max_offset, options.offset_levels, rng);
  if (feature.kind == FeatureKind::kTwoOffsets) {
    feature.du2 = LogSpacedSigned(options.min_offset, options.max_offset, options.offset_levels, rng);
    feature.dv2 = LogSpacedSigned(options.min_offset, options.max_offset, options.offset_levels, rng);
  }
  // One threshold in (2 levels + 1) is zero: "closer or farther" tests.
  feature.threshold = rng.UniformIndex(static_cast<std::uint64_t>(2 * options.threshold_levels + 1)) == 0
                          ? 0.0f
                          : LogSpacedSigned(options.min_threshold, options.max_threshold, options.threshold_levels, rng);
  return feature;
}

std::vector<float> FeatureThresholds(const FeatureSamplingOptions& options) {
  options.Check();
  std::vector<float> thresholds;
  for (int level = options.threshold_levels - 1; level >= 0; --level) {
    thresholds.push_back(-static_cast<float>(LogSpaced(options.min_threshold, options.max_threshold, options.threshold_levels, level)));
  }
  thresholds.push_back(0.0f);
  for (int level = 0; level < options.threshold_levels; ++level) {
    thresholds.push_back(static_cast<float>(LogSpaced(options.min_threshold, options.max_threshold, options.threshold_levels, level)));
  }
  return thresholds;
}

}  // namespace handpose
