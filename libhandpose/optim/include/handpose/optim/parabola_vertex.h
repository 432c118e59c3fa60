// The refinement step of a line search over a few evenly spaced points: where the parabola through
// three neighbouring points has its minimum. The scale searches of the shape estimate
// (fit_dataset.h, calibrate_hand_shape.h) score a few scales and refine the best with it.
#pragma once

#include <optional>

namespace handpose {

// The abscissa of the minimum of the parabola through (x - h, a), (x, b), (x + h, c), or none where
// the parabola does not open upwards.
inline std::optional<double> ParabolaVertex(double x, double h, double a, double b, double c) {
  const double curvature = a - 2 * b + c;
  if (!(curvature > 0)) return std::nullopt;
  return x + 0.5 * h * (a - c) / curvature;
}

}  // namespace handpose
