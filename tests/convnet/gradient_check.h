// Finite-difference gradient checks for the ConvNet's layers (in double, so central differences are
// accurate to ~1e-9 and a wrong backward pass cannot hide in float noise).
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "handpose/core/random.h"

namespace handpose::testing {

inline std::vector<double> RandomVector(std::size_t count, std::uint64_t seed, double low = -1, double high = 1) {
  Rng rng(seed);
  std::vector<double> values(count);
  for (double& v : values) v = rng.Uniform(low, high);
  return values;
}

// Largest relative error |analytic - numeric| / max(|analytic| + |numeric|, floor) over every entry of
// `values`, where loss() reads `values` and analytic[i] is the claimed d loss / d values[i].
inline double MaxRelativeGradientError(std::vector<double>& values, const std::vector<double>& analytic,
                                       const std::function<double()>& loss, double step = 1e-6, double floor = 1e-7) {
  double worst = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double saved = values[i];
    values[i] = saved + step;
    const double plus = loss();
    values[i] = saved - step;
    const double minus = loss();
    values[i] = saved;
    const double numeric = (plus - minus) / (2 * step);
    worst =
        std::max(worst, std::abs(analytic[i] - numeric) / std::max(std::abs(analytic[i]) + std::abs(numeric), floor));
  }
  return worst;
}

inline double Dot(const double* a, const std::vector<double>& b) {
  double sum = 0;
  for (std::size_t i = 0; i < b.size(); ++i) sum += a[i] * b[i];
  return sum;
}

}  // namespace handpose::testing
