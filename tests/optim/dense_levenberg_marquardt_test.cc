#include "handpose/optim/dense_levenberg_marquardt.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "handpose/core/error.h"

namespace handpose {
namespace {

// y = a exp(b t) sampled without noise at t = 0, 0.1, ..., 1.9.
DenseResidualFunction ExponentialResiduals(double a, double b) {
  return [a, b](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
    for (Eigen::Index i = 0; i < out.size(); ++i) {
      const double t = 0.1 * static_cast<double>(i);
      out[i] = x[0] * std::exp(x[1] * t) - a * std::exp(b * t);
    }
  };
}

TEST(DenseLevenbergMarquardtTest, FitsACurve) {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd x(2);
  x << 1.0, 0.0;
  DenseLevenbergMarquardtOptions options;
  options.max_iterations = 50;
  const int iterations = MinimizeDenseLevenbergMarquardt(ExponentialResiduals(2.5, -1.3), 20, x,
                                                         Eigen::VectorXd::Constant(2, -inf),
                                                         Eigen::VectorXd::Constant(2, inf), options);
  EXPECT_NEAR(x[0], 2.5, 1e-6);
  EXPECT_NEAR(x[1], -1.3, 1e-6);
  EXPECT_GT(iterations, 1);
  EXPECT_LE(iterations, 50);
}

TEST(DenseLevenbergMarquardtTest, KeepsEveryStepWithinTheBounds) {
  Eigen::VectorXd x(2);
  x << 1.0, 0.0;
  const Eigen::Vector2d lower(0.0, -0.5), upper(2.0, 0.5);
  DenseLevenbergMarquardtOptions options;
  options.max_iterations = 50;
  MinimizeDenseLevenbergMarquardt(ExponentialResiduals(2.5, -1.3), 20, x, lower, upper, options);
  // The unconstrained optimum lies outside; the result sits on the bounds it would cross.
  EXPECT_GE(x[0], 0.0);
  EXPECT_LE(x[0], 2.0);
  EXPECT_NEAR(x[1], -0.5, 1e-9);
}

TEST(DenseLevenbergMarquardtTest, RejectsBadOptionsAndSizes) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  const Eigen::VectorXd bounds = Eigen::VectorXd::Zero(2);
  DenseLevenbergMarquardtOptions options;
  options.max_iterations = 0;
  EXPECT_THROW(MinimizeDenseLevenbergMarquardt(ExponentialResiduals(1, 1), 5, x, bounds, bounds, options), Error);
  options = {};
  options.relative_step = 0;
  EXPECT_THROW(MinimizeDenseLevenbergMarquardt(ExponentialResiduals(1, 1), 5, x, bounds, bounds, options), Error);
  EXPECT_THROW(MinimizeDenseLevenbergMarquardt(ExponentialResiduals(1, 1), 0, x, bounds, bounds), Error);
  EXPECT_THROW(MinimizeDenseLevenbergMarquardt(ExponentialResiduals(1, 1), 5, x, Eigen::VectorXd::Zero(3), bounds), Error);
}

}  // namespace
}  // namespace handpose
