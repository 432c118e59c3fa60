// How much to trust a heat-map peak, from how wide it is (beyond the paper). A lobe's share of its
// map's mass (HeatmapPeak::confidence) is nearly always 1, even where the network is wrong; the
// fitted Gaussian's width is not: on nyu-heldout-sequence the fifth of the peaks with the widest
// fits (geometric mean deviation over 1.29 heat-map px, fitted to the lobe alone) lie 13.3 image px
// from the truth on average against 2.5 px for the sharpest fifth (docs/results.md, "Tracking").
// A wide peak is the network hesitating, so its keypoint should weigh less in the IK; the weight is
//   min(1, (reference_sigma / sqrt(s_u s_v))^exponent),
// 1 for peaks at least as sharp as the reference, falling as a power of the width beyond it. The
// tracker's default (hand_tracker.h) is reference 1.0 px, exponent 2, with peaks fitted with a 1 px
// margin.
#pragma once

#include "handpose/convnet/fit_heatmap_peak.h"

namespace handpose {

struct PeakSpreadWeightOptions {
  // The width (heat-map px, geometric mean of the two deviations) at and below which a peak keeps its
  // full weight; 0: off, every peak weighs 1.
  double reference_sigma = 0;
  // How fast the weight falls beyond it: the width ratio's power (2: as the inverse of the variance).
  double exponent = 2;

  void Check() const;
};

// In (0, 1]; 1 when options are off or the peak is invalid (its confidence is 0 anyway).
double PeakSpreadWeight(const HeatmapPeak& peak, const PeakSpreadWeightOptions& options);

}  // namespace handpose
