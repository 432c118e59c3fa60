#include "handpose/ik/ik_levenberg_marquardt.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "handpose/core/error.h"
#include "handpose/model/reduced_pose.h"

namespace handpose {
namespace {

struct IkResidualFunctor {
  const IkObjective* objective;
  const std::vector<IkTarget>* targets;
  // Set for 23-DOF fits: the removed coefficients come from here.
  const PoseCoefficients* fixed;

  template <typename T>
  bool operator()(const T* parameters, const T* scale, T* residuals) const {
    T expanded[kPoseCoefficientCount];
    const T* coefficients = parameters;
    if (fixed != nullptr) {
      ExpandReducedPose(parameters, *fixed, expanded);
      coefficients = expanded;
    }
    std::vector<RigidTransform<T>> joints;
    objective->Residuals(coefficients, scale[0], *targets, joints, residuals);
    return true;
  }
};

// The dense LM of IkLevenbergMarquardtBackend::kDense on parameters x (reduced or full) with the
// angle bounds lower/upper; returns the iterations run.
int MinimizeDense(const IkResidualFunctor& functor, double scale, Eigen::VectorXd& x, const Eigen::VectorXd& lower,
                  const Eigen::VectorXd& upper, int residual_count, const IkLevenbergMarquardtOptions& options) {
  const Eigen::Index n = x.size();
  Eigen::VectorXd r(residual_count), r_trial(residual_count), r_plus(residual_count), r_minus(residual_count);
  Eigen::MatrixXd jacobian(residual_count, n);
  Eigen::VectorXd trial(n), step(n), point(n);
  const auto residuals = [&](const Eigen::VectorXd& at, Eigen::VectorXd& out) { functor(at.data(), &scale, out.data()); };
  residuals(x, r);
  double cost = 0.5 * r.squaredNorm();
  double mu = -1, nu = 2;
  int iteration = 0;
  for (; iteration < options.max_iterations; ++iteration) {
    point = x;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(x[i]));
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

}  // namespace

void IkLevenbergMarquardtOptions::Check() const {
  constexpr const char* context = "IkLevenbergMarquardtOptions";
  CheckInput(min_scale > 0 && min_scale <= max_scale && std::isfinite(max_scale), context,
             "need 0 < min_scale <= max_scale");
  CheckInput(max_iterations >= 1, context, "max_iterations must be >= 1");
  CheckInput(function_tolerance > 0, context, "function_tolerance must be > 0");
}

IkLevenbergMarquardtResult MinimizeIkLevenbergMarquardt(const IkObjective& objective,
                                                        const std::vector<IkTarget>& targets,
                                                        const PoseCoefficients& start, double scale,
                                                        const IkLevenbergMarquardtOptions& options) {
  options.Check();
  CheckInput(!targets.empty(), "MinimizeIkLevenbergMarquardt", "no targets");
  CheckPoseCoefficients(start, "MinimizeIkLevenbergMarquardt start");
  CheckInput(std::isfinite(scale) && scale > 0, "MinimizeIkLevenbergMarquardt", "scale must be positive");
  IkLevenbergMarquardtResult result;
  result.coefficients = start;
  const auto& table = PoseCoefficientTable();
  for (int i = coeff::kWristTheta; i < kPoseCoefficientCount; ++i) {
    const CoefficientInfo& info = table[static_cast<std::size_t>(i)];
    result.coefficients[i] = std::clamp(result.coefficients[i], info.lower, info.upper);
  }
  result.scale = options.fit_scale ? std::clamp(scale, options.min_scale, options.max_scale) : scale;

  const PoseCoefficients fixed = result.coefficients;
  ReducedPose reduced = ReducePose(result.coefficients);
  double* parameters = options.reduced ? reduced.data() : result.coefficients.data();
  const int parameter_count = options.reduced ? kReducedPoseCount : kPoseCoefficientCount;
  const int residual_count = static_cast<int>(3 * targets.size());

  if (options.backend == IkLevenbergMarquardtBackend::kDense && !options.fit_scale) {
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(parameters, parameter_count);
    Eigen::VectorXd lower = Eigen::VectorXd::Constant(parameter_count, -std::numeric_limits<double>::infinity());
    Eigen::VectorXd upper = Eigen::VectorXd::Constant(parameter_count, std::numeric_limits<double>::infinity());
    for (int p = 0; p < parameter_count; ++p) {
      const int i = options.reduced ? ReducedPoseCoefficients()[static_cast<std::size_t>(p)] : p;
      if (i < coeff::kWristTheta) continue;
      lower[p] = table[static_cast<std::size_t>(i)].lower;
      upper[p] = table[static_cast<std::size_t>(i)].upper;
    }
    const IkResidualFunctor functor{&objective, &targets, options.reduced ? &fixed : nullptr};
    result.iterations = MinimizeDense(functor, result.scale, x, lower, upper, residual_count, options);
    Eigen::Map<Eigen::VectorXd>(parameters, parameter_count) = x;
    if (options.reduced) result.coefficients = ExpandReducedPose(reduced, fixed);
    result.value = objective.Value(result.coefficients, result.scale, targets);
    return result;
  }

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  auto* functor = new IkResidualFunctor{&objective, &targets, options.reduced ? &fixed : nullptr};
  ceres::CostFunction* cost = nullptr;
  if (options.numeric_derivatives && options.reduced) {
    cost = new ceres::NumericDiffCostFunction<IkResidualFunctor, ceres::CENTRAL, ceres::DYNAMIC, kReducedPoseCount, 1>(
        functor, ceres::TAKE_OWNERSHIP, residual_count);
  } else if (options.numeric_derivatives) {
    cost = new ceres::NumericDiffCostFunction<IkResidualFunctor, ceres::CENTRAL, ceres::DYNAMIC,
                                              kPoseCoefficientCount, 1>(functor, ceres::TAKE_OWNERSHIP,
                                                                        residual_count);
  } else if (options.reduced) {
    cost = new ceres::AutoDiffCostFunction<IkResidualFunctor, ceres::DYNAMIC, kReducedPoseCount, 1>(functor,
                                                                                                    residual_count);
  } else {
    cost = new ceres::AutoDiffCostFunction<IkResidualFunctor, ceres::DYNAMIC, kPoseCoefficientCount, 1>(
        functor, residual_count);
  }
  problem.AddResidualBlock(cost, nullptr, parameters, &result.scale);
  for (int p = 0; p < parameter_count; ++p) {
    const int i = options.reduced ? ReducedPoseCoefficients()[static_cast<std::size_t>(p)] : p;
    if (i < coeff::kWristTheta) continue;
    const CoefficientInfo& info = table[static_cast<std::size_t>(i)];
    problem.SetParameterLowerBound(parameters, p, info.lower);
    problem.SetParameterUpperBound(parameters, p, info.upper);
  }
  if (options.fit_scale) {
    problem.SetParameterLowerBound(&result.scale, 0, options.min_scale);
    problem.SetParameterUpperBound(&result.scale, 0, options.max_scale);
  } else {
    problem.SetParameterBlockConstant(&result.scale);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  solver.function_tolerance = options.function_tolerance;
  solver.parameter_tolerance = 1e-10;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  result.iterations = static_cast<int>(summary.iterations.size());
  if (options.reduced) result.coefficients = ExpandReducedPose(reduced, fixed);
  result.value = objective.Value(result.coefficients, result.scale, targets);
  return result;
}

}  // namespace handpose
