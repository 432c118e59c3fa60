#include "handpose/convnet/fit_heatmap_peak.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <ceres/ceres.h>

#include "handpose/core/error.h"

namespace handpose {
namespace {

// Residuals of the Gaussian over a window: parameters (a, u, v, log s_u, log s_v).
struct GaussianResidual {
  const std::vector<Eigen::Vector2d>* positions;
  const std::vector<double>* values;

  template <typename T>
  bool operator()(const T* const p, T* residuals) const {
    const T inverse_u = T(0.5) * exp(T(-2) * p[3]), inverse_v = T(0.5) * exp(T(-2) * p[4]);
    for (std::size_t i = 0; i < values->size(); ++i) {
      const T dx = T((*positions)[i].x()) - p[1], dy = T((*positions)[i].y()) - p[2];
      residuals[i] = p[0] * exp(-dx * dx * inverse_u - dy * dy * inverse_v) - T((*values)[i]);
    }
    return true;
  }
};

struct Lobe {
  std::vector<int> pixels;  // indices into the map
  double mass = 0;          // share of the normalised map
  bool has_maximum = false;
};

// The map thresholded and normalised (sum 1), and its 8-connected lobes, the one holding the maximum
// first, then by mass.
std::vector<Lobe> FindLobes(std::span<const float> map, int size, const HeatmapPeakOptions& options,
                            std::vector<double>& normalised) {
  const auto count = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
  normalised.assign(count, 0.0);
  std::size_t argmax = 0;
  for (std::size_t i = 1; i < count; ++i) {
    if (map[i] > map[argmax]) argmax = i;
  }
  const double threshold = std::max(options.absolute_threshold, options.relative_threshold * map[argmax]);
  double sum = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double value = map[i];
    if (std::isfinite(value) && value > 0 && value >= threshold) {
      normalised[i] = value;
      sum += value;
    }
  }
  std::vector<Lobe> lobes;
  if (sum <= 0) return lobes;
  for (double& value : normalised) value /= sum;
  std::vector<int> label(count, -1);
  for (std::size_t seed = 0; seed < count; ++seed) {
    if (normalised[seed] <= 0 || label[seed] >= 0) continue;
    Lobe lobe;
    std::vector<int> stack = {static_cast<int>(seed)};
    label[seed] = static_cast<int>(lobes.size());
    while (!stack.empty()) {
      const int index = stack.back();
      stack.pop_back();
      lobe.pixels.push_back(index);
      lobe.mass += normalised[static_cast<std::size_t>(index)];
      lobe.has_maximum = lobe.has_maximum || static_cast<std::size_t>(index) == argmax;
      const int x = index % size, y = index / size;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= size || ny >= size) continue;
          const auto n = static_cast<std::size_t>(ny * size + nx);
          if (normalised[n] > 0 && label[n] < 0) {
            label[n] = static_cast<int>(lobes.size());
            stack.push_back(static_cast<int>(n));
          }
        }
      }
    }
    std::sort(lobe.pixels.begin(), lobe.pixels.end());
    lobes.push_back(std::move(lobe));
  }
  std::stable_sort(lobes.begin(), lobes.end(), [](const Lobe& a, const Lobe& b) {
    if (a.has_maximum != b.has_maximum) return a.has_maximum;
    return a.mass > b.mass;
  });
  return lobes;
}

// Fits the Gaussian to one lobe (every other pixel of the window read as 0).
HeatmapPeak FitLobe(const Lobe& lobe, int lobe_count, const std::vector<double>& normalised, int size,
                    const HeatmapPeakOptions& options) {
  HeatmapPeak peak;
  peak.valid = true;
  peak.lobes = lobe_count;
  peak.lobe_pixels = static_cast<int>(lobe.pixels.size());
  peak.confidence = lobe.mass;
  // Moments of the lobe: the start, and the answer if the fit fails.
  int x0 = size, y0 = size, x1 = -1, y1 = -1;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double maximum = 0;
  for (int index : lobe.pixels) {
    const int x = index % size, y = index / size;
    x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    const double w = normalised[static_cast<std::size_t>(index)];
    mean += w * Eigen::Vector2d(x, y);
    maximum = std::max(maximum, w);
  }
  mean /= lobe.mass;
  Eigen::Vector2d variance = Eigen::Vector2d::Zero();
  for (int index : lobe.pixels) {
    const Eigen::Vector2d d = Eigen::Vector2d(index % size, index / size) - mean;
    variance += normalised[static_cast<std::size_t>(index)] * d.cwiseProduct(d);
  }
  variance /= lobe.mass;
  peak.uv = mean;
  peak.amplitude = maximum;
  peak.sigma = variance.cwiseMax(0.25).cwiseSqrt();

  std::vector<Eigen::Vector2d> positions;
  std::vector<double> values;
  std::vector<char> in_lobe(normalised.size(), 0);
  for (int index : lobe.pixels) in_lobe[static_cast<std::size_t>(index)] = 1;
  for (int index : lobe.pixels) {
    positions.emplace_back(index % size, index / size);
    values.push_back(normalised[static_cast<std::size_t>(index)]);
  }
  const int m = options.fit_margin_px;
  for (int y = std::max(0, y0 - m); m > 0 && y <= std::min(size - 1, y1 + m); ++y) {
    for (int x = std::max(0, x0 - m); x <= std::min(size - 1, x1 + m); ++x) {
      const auto index = static_cast<std::size_t>(y * size + x);
      if (in_lobe[index]) continue;
      positions.emplace_back(x, y);
      values.push_back(0.0);
    }
  }
  // Five parameters need more than five pixels.
  if (values.size() <= 5) return peak;
  double p[5] = {maximum, mean.x(), mean.y(), std::log(peak.sigma.x()), std::log(peak.sigma.y())};
  ceres::Problem problem;
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<GaussianResidual, ceres::DYNAMIC, 5>(
                               new GaussianResidual{&positions, &values}, static_cast<int>(values.size())),
                           nullptr, p);
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  const Eigen::Vector2d uv(p[1], p[2]), sigma(std::exp(p[3]), std::exp(p[4]));
  const bool inside = uv.x() >= x0 - m - 0.5 && uv.x() <= x1 + m + 0.5 && uv.y() >= y0 - m - 0.5 &&
                      uv.y() <= y1 + m + 0.5;
  if (summary.IsSolutionUsable() && uv.allFinite() && sigma.allFinite() && inside && p[0] > 0 &&
      sigma.maxCoeff() < size) {
    peak.uv = uv;
    peak.sigma = sigma;
    peak.amplitude = p[0];
    peak.fit_converged = true;
  }
  return peak;
}

HeatmapPeak InvalidPeak(int size) {
  HeatmapPeak peak;
  peak.uv = Eigen::Vector2d::Constant(0.5 * (size - 1));
  return peak;
}

void CheckMaps(std::span<const float> maps, int count, int size) {
  CheckInput(size >= 1 && count >= 1, "heat-map peaks", "needs at least one map of side >= 1");
  CheckInput(maps.size() == static_cast<std::size_t>(count) * static_cast<std::size_t>(size) * size,
             "heat-map peaks", "got " + std::to_string(maps.size()) + " values for " + std::to_string(count) +
                                   " maps of " + std::to_string(size) + "^2");
}

}  // namespace

void HeatmapPeakOptions::Check() const {
  const std::string context = "HeatmapPeakOptions";
  CheckInput(std::isfinite(relative_threshold) && relative_threshold >= 0 && relative_threshold < 1, context,
             "relative_threshold must lie in [0, 1)");
  CheckInput(std::isfinite(absolute_threshold), context, "absolute_threshold must be finite");
  CheckInput(fit_margin_px >= 0, context, "fit_margin_px must be >= 0");
  CheckInput(max_iterations >= 1, context, "max_iterations must be >= 1");
  CheckInput(std::isfinite(claim_distance_px) && claim_distance_px >= 0, context, "claim_distance_px must be >= 0");
  CheckInput(std::isfinite(min_alternative_confidence) && min_alternative_confidence >= 0 &&
                 min_alternative_confidence <= 1,
             context, "min_alternative_confidence must lie in [0, 1]");
}

HeatmapPeak FitHeatmapPeak(std::span<const float> map, int size, const HeatmapPeakOptions& options) {
  options.Check();
  CheckMaps(map, 1, size);
  std::vector<double> normalised;
  const std::vector<Lobe> lobes = FindLobes(map, size, options, normalised);
  if (lobes.empty()) return InvalidPeak(size);
  return FitLobe(lobes.front(), static_cast<int>(lobes.size()), normalised, size, options);
}

std::vector<HeatmapPeak> FitHeatmapPeaks(std::span<const float> maps, int count, int size,
                                         const HeatmapPeakOptions& options) {
  options.Check();
  CheckMaps(maps, count, size);
  const auto plane = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
  std::vector<std::vector<double>> normalised(static_cast<std::size_t>(count));
  std::vector<std::vector<Lobe>> lobes(static_cast<std::size_t>(count));
  std::vector<HeatmapPeak> peaks(static_cast<std::size_t>(count), InvalidPeak(size));
  for (int k = 0; k < count; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    lobes[ks] = FindLobes(maps.subspan(ks * plane, plane), size, options, normalised[ks]);
    if (!lobes[ks].empty()) {
      peaks[ks] = FitLobe(lobes[ks].front(), static_cast<int>(lobes[ks].size()), normalised[ks], size, options);
    }
  }
  // Most confident first; each later map yields a lobe that a stronger one already holds.
  std::vector<int> order(static_cast<std::size_t>(count));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return peaks[static_cast<std::size_t>(a)].confidence > peaks[static_cast<std::size_t>(b)].confidence;
  });
  std::vector<Eigen::Vector2d> claimed;
  const auto is_claimed = [&](const Eigen::Vector2d& uv) {
    return std::any_of(claimed.begin(), claimed.end(),
                       [&](const Eigen::Vector2d& c) { return (c - uv).norm() < options.claim_distance_px; });
  };
  for (int k : order) {
    const auto ks = static_cast<std::size_t>(k);
    if (!peaks[ks].valid) continue;
    if (is_claimed(peaks[ks].uv)) {
      for (std::size_t l = 1; l < lobes[ks].size(); ++l) {
        if (lobes[ks][l].mass < options.min_alternative_confidence) continue;
        const HeatmapPeak alternative =
            FitLobe(lobes[ks][l], static_cast<int>(lobes[ks].size()), normalised[ks], size, options);
        if (!is_claimed(alternative.uv)) {
          peaks[ks] = alternative;
          break;
        }
      }
    }
    claimed.push_back(peaks[ks].uv);
  }
  return peaks;
}

}  // namespace handpose
