#include "handpose/convnet/peak_spread_weight.h"

#include <cmath>

#include "handpose/core/error.h"

namespace handpose {

void PeakSpreadWeightOptions::Check() const {
  CheckInput(std::isfinite(reference_sigma) && reference_sigma >= 0, "PeakSpreadWeightOptions",
             "reference_sigma must be >= 0 (0: off)");
  CheckInput(std::isfinite(exponent) && exponent > 0, "PeakSpreadWeightOptions", "exponent must be positive");
}

double PeakSpreadWeight(const HeatmapPeak& peak, const PeakSpreadWeightOptions& options) {
  if (options.reference_sigma <= 0 || !peak.valid) return 1.0;
  const double width = std::sqrt(std::abs(peak.sigma.x() * peak.sigma.y()));
  if (!(width > options.reference_sigma)) return 1.0;  // also a degenerate (0 or NaN) fit
  return std::pow(options.reference_sigma / width, options.exponent);
}

}  // namespace handpose
