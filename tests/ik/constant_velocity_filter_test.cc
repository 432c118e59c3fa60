#include "handpose/ik/constant_velocity_filter.h"

#include <gtest/gtest.h>

#include <cmath>

#include "handpose/core/error.h"
#include "handpose/core/random.h"

namespace handpose {
namespace {

// Jitter: the RMS second difference of a track; error: RMS distance to the truth.
struct TrackFigures {
  double jitter = 0;
  double error = 0;
};

TrackFigures Figures(const std::vector<Eigen::VectorXd>& track, const std::vector<Eigen::VectorXd>& truth, int skip) {
  TrackFigures figures;
  int n = 0;
  for (std::size_t t = static_cast<std::size_t>(skip); t + 1 < track.size(); ++t) {
    figures.jitter += (track[t + 1] - 2 * track[t] + track[t - 1]).squaredNorm();
    figures.error += (track[t] - truth[t]).squaredNorm();
    ++n;
  }
  figures.jitter = std::sqrt(figures.jitter / n);
  figures.error = std::sqrt(figures.error / n);
  return figures;
}

TEST(ConstantVelocityFilter, ReducesJitterOnANoisyConstantVelocityTrack) {
  Rng rng(7);
  std::vector<Eigen::VectorXd> truth, noisy, filtered;
  ConstantVelocityFilterOptions options;
  options.process_noise = 0.05;
  options.measurement_noise = 2.0;
  ConstantVelocityFilter filter(3, options);
  for (int t = 0; t < 300; ++t) {
    const Eigen::Vector3d x(1.5 * t, -0.7 * t, 600 + 0.3 * t);
    Eigen::VectorXd z = x;
    for (int c = 0; c < 3; ++c) z[c] += rng.Normal(0, 2.0);
    Eigen::VectorXd out(3);
    filter.Update(z, out);
    truth.push_back(x);
    noisy.push_back(z);
    filtered.push_back(out);
  }
  const TrackFigures raw = Figures(noisy, truth, 30);
  const TrackFigures smooth = Figures(filtered, truth, 30);
  EXPECT_LT(smooth.jitter, 0.2 * raw.jitter);
  EXPECT_LT(smooth.error, 0.6 * raw.error);  // no lag on constant velocity: the error falls too
}

TEST(ConstantVelocityFilter, FirstUpdateReturnsTheMeasurementAndResetRestarts) {
  ConstantVelocityFilter filter(2);
  Eigen::VectorXd out(2);
  filter.Update(Eigen::Vector2d(3, 4), out);
  EXPECT_EQ(out, Eigen::Vector2d(3, 4));
  filter.Update(Eigen::Vector2d(5, 4), out);
  EXPECT_GT(out[0], 3);
  EXPECT_LT(out[0], 5);
  filter.Reset();
  filter.Update(Eigen::Vector2d(-1, -1), out);
  EXPECT_EQ(out, Eigen::Vector2d(-1, -1));
  EXPECT_THROW(filter.Update(Eigen::Vector3d(1, 2, 3), out), Error);
  ConstantVelocityFilterOptions bad;
  bad.process_noise = 0;
  EXPECT_THROW(ConstantVelocityFilter(2, bad), Error);
}

}  // namespace
}  // namespace handpose
