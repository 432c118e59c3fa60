#include "handpose/optim/dense_levenberg_marquardt.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

#include "handpose/core/error.h"

namespace handpose {

void DenseLevenbergMarquardtOptions::Check() const {
  constexpr const char* context = "DenseLevenbergMarquardtOptions";
  CheckInput(max_iterations >= 1, context, "max_iterations must be >= 1");
  CheckInput(std::isfinite(function_tolerance) && function_tolerance > 0, context, "function_tolerance must be > 0");
  CheckInput(std::isfinite(relative_step) && relative_step > 0, context, "relative_step must be > 0");
}

int MinimizeDenseLevenbergMarquardt(const DenseResidualFunction& residuals, int residual_count, Eigen::VectorXd& x,
                                    const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                    const DenseLevenbergMarquardtOptions& options) {
  options.Check();
  CheckInput(residual_count >= 1, "MinimizeDenseLevenbergMarquardt", "no residuals");
  CheckInput(lower.size() == x.size() && upper.size() == x.size(), "MinimizeDenseLevenbergMarquardt",
             "bounds and x differ in size");
  const Eigen::Index n = x.size();
  Eigen::VectorXd r(residual_count), r_trial(residual_count), r_plus(residual_count), r_minus(residual_count);
  Eigen::MatrixXd jacobian(residual_count, n);
  Eigen::VectorXd trial(n), step(n), point(n);
  residuals(x, r);
  double cost = 0.5 * r.squaredNorm();
  double mu = -1, nu = 2;
  int iteration = 0;
  for (; iteration < options.max_iterations; ++iteration) {
    point = x;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double h = options.relative_step * std::max(1.0, std::abs(x[i]));
      point[i] = x[i] + h;
      residuals(point, r_plus);
      point[i] = x[i] - h;
      residuals(point, r_minus);
      point[i] = x[i];
      jacobian.col(i) = (r_plus - r_minus) / (2 * h);
    }
    const Eigen::MatrixXd hessian = jacobian.transpose() * jacobian;
    const Eigen::VectorXd gradient = jacobian.transpose() * r;
    if (gradient.lpNorm<Eigen::Infinity>() < 1e-12) break;
    if (mu < 0) mu = 1e-4 * hessian.diagonal().maxCoeff();
    bool accepted = false;
    while (!accepted) {
      Eigen::MatrixXd damped = hessian;
      damped.diagonal() += mu * (hessian.diagonal().array() + 1e-9).matrix();
      step = damped.ldlt().solve(-gradient);
      trial = (x + step).cwiseMax(lower).cwiseMin(upper);
      step = trial - x;
      residuals(trial, r_trial);
      const double trial_cost = 0.5 * r_trial.squaredNorm();
      const double predicted = -(gradient.dot(step) + 0.5 * step.dot(hessian * step));
      if (trial_cost < cost && predicted > 0) {
        const double rho = (cost - trial_cost) / predicted;
        const bool converged = cost - trial_cost < options.function_tolerance * cost;
        x = trial;
        r = r_trial;
        cost = trial_cost;
        mu *= std::max(1.0 / 3.0, 1 - std::pow(2 * rho - 1, 3));
        nu = 2;
        accepted = true;
        if (converged) return iteration + 1;
      } else {
        mu *= nu;
        nu *= 2;
        if (!std::isfinite(mu) || mu > 1e12 || step.lpNorm<Eigen::Infinity>() < 1e-12) return iteration + 1;
      }
    }
  }
  return iteration;
}

}  // namespace handpose
