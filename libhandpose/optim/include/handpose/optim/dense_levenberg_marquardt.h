// A small dense Levenberg-Marquardt for least squares with a handful of parameters and box bounds:
// minimises 0.5 |r(x)|^2 with Jacobians by central differences, Nielsen's damping update, and every
// step projected into [lower, upper]. It has none of Ceres' per-call set-up, which dominates when a
// problem of ~20 parameters and ~50-300 residuals is solved in a few iterations, hundreds of times a
// second (the tracker's IK and its depth refinement).
#pragma once

#include <functional>

#include <Eigen/Core>

namespace handpose {

struct DenseLevenbergMarquardtOptions {
  // Iteration budget (>= 1); an iteration is one Jacobian and the damped steps until one is taken.
  int max_iterations = 8;
  // Stop when a taken step lowers the cost by less than this fraction of it (> 0).
  double function_tolerance = 1e-8;
  // Central-difference step relative to max(1, |x_i|) (> 0).
  double relative_step = 1e-6;

  void Check() const;
};

// residuals(x, out) writes the residual_count residuals at x into out (already sized).
using DenseResidualFunction = std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd& out)>;

// Minimises from x (in place; it must lie within the bounds, which may be infinite) and returns the
// iterations run. Deterministic.
int MinimizeDenseLevenbergMarquardt(const DenseResidualFunction& residuals, int residual_count, Eigen::VectorXd& x,
                                    const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                    const DenseLevenbergMarquardtOptions& options = {});

}  // namespace handpose
