// The weak learners of the per-pixel hand/background forest (paper section 3, after Shotton et al.
// 2011). At pixel x = (u, v) with depth d = I(x):
//   depth difference:  f = I(x + o1 / d) - I(x)
//   two offsets:       f = I(x + o1 / d) - I(x + o2 / d)
// with offsets o in pixel-millimetres, so that they shrink with distance and the feature is depth
// invariant; the learner sends x left when f < threshold. Reads outside the image or at missing depth
// (0) return kBackgroundDepthMm, a large constant, so that the hand's silhouette is a strong feature.
// Offsets and thresholds are drawn from discrete sets linear in log space (both signs): the paper
// stresses that a large dynamic range of offsets matters.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "handpose/core/random.h"

namespace handpose {

inline constexpr float kBackgroundDepthMm = 10000.0f;

enum class FeatureKind : std::uint8_t { kDepthDifference = 0, kTwoOffsets = 1 };

struct DepthFeature {
  FeatureKind kind = FeatureKind::kDepthDifference;
  float du1 = 0, dv1 = 0;  // pixel * mm
  float du2 = 0, dv2 = 0;  // pixel * mm (two-offset features only)
  float threshold = 0;     // mm
};

// I at (u, v) with the background rule above.
inline float DepthOrBackground(const cv::Mat& depth, int u, int v) {
  if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) return kBackgroundDepthMm;
  const std::uint16_t d = depth.ptr<std::uint16_t>(v)[u];
  return d == 0 ? kBackgroundDepthMm : static_cast<float>(d);
}

// An offset (pixel * mm) at depth 1 / inverse, in whole pixels (rounded half away from zero).
inline int ScaledOffset(float offset, float inverse) { return static_cast<int>(offset * inverse + (offset >= 0 ? 0.5f : -0.5f)); }

// The response f at pixel (u, v), whose depth d > 0 (the caller only classifies pixels with depth),
// the offsets scaled by inverse (1 / d for the camera the forest was trained for, s / d for a camera
// whose focal length is s times that one's).
inline float FeatureResponse(const DepthFeature& feature, const cv::Mat& depth, int u, int v, float d, float inverse) {
  const float first = DepthOrBackground(depth, u + ScaledOffset(feature.du1, inverse), v + ScaledOffset(feature.dv1, inverse));
  if (feature.kind == FeatureKind::kDepthDifference) return first - d;
  const float second = DepthOrBackground(depth, u + ScaledOffset(feature.du2, inverse), v + ScaledOffset(feature.dv2, inverse));
  return first - second;
}
inline float FeatureResponse(const DepthFeature& feature, const cv::Mat& depth, int u, int v, float d) {
  return FeatureResponse(feature, depth, u, v, d, 1.0f / d);
}

struct FeatureSamplingOptions {
  // Offset magnitudes (pixel * mm): at 1 m, 1 to 150 pixels.
  float min_offset = 1000;
  float max_offset = 150000;
  int offset_levels = 32;
  // Threshold magnitudes (mm), plus zero.
  float min_threshold = 2;
  float max_threshold = 600;
  int threshold_levels = 24;
  // Share of two-offset features (the rest are depth differences).
  double two_offset_share = 0.5;

  void Check() const;
};

// A random feature from the discrete log-spaced sets.
DepthFeature SampleDepthFeature(const FeatureSamplingOptions& options, Rng& rng);

// The whole discrete threshold set, ascending: -max..-min, 0, min..max (2 threshold_levels + 1 values).
// Training scores every threshold of a sampled offset pair at the cost of one response per pixel.
std::vector<float> FeatureThresholds(const FeatureSamplingOptions& options);

}  // namespace handpose
