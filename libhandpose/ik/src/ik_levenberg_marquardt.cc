#include "handpose/ik/ik_levenberg_marquardt.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "handpose/core/error.h"
#include "handpose/ik/angle_bounds.h"
#include "handpose/model/reduced_pose.h"
#include "handpose/optim/dense_levenberg_marquardt.h"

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
  result.coefficients = ClampAnglesToBounds(start);
  result.scale = options.fit_scale ? std::clamp(scale, options.min_scale, options.max_scale) : scale;

  const PoseCoefficients fixed = result.coefficients;
  ReducedPose reduced = ReducePose(result.coefficients);
  double* parameters = options.reduced ? reduced.data() : result.coefficients.data();
  const int parameter_count = options.reduced ? kReducedPoseCount : kPoseCoefficientCount;
  const int residual_count = objective.ResidualCount(targets.size());

  if (options.backend == IkLevenbergMarquardtBackend::kDense && !options.fit_scale) {
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(parameters, parameter_count);
    Eigen::VectorXd lower, upper;
    AngleBoundsOfParameters(options.reduced, lower, upper);
    const IkResidualFunctor functor{&objective, &targets, options.reduced ? &fixed : nullptr};
    const double fixed_scale = result.scale;
    const DenseResidualFunction residuals = [&](const Eigen::VectorXd& at, Eigen::VectorXd& out) {
      functor(at.data(), &fixed_scale, out.data());
    };
    DenseLevenbergMarquardtOptions dense;
    dense.max_iterations = options.max_iterations;
    dense.function_tolerance = options.function_tolerance;
    result.iterations = MinimizeDenseLevenbergMarquardt(residuals, residual_count, x, lower, upper, dense);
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
  Eigen::VectorXd lower, upper;
  AngleBoundsOfParameters(options.reduced, lower, upper);
  for (int p = 0; p < parameter_count; ++p) {
    if (!std::isfinite(lower[p])) continue;  // position and orientation
    problem.SetParameterLowerBound(parameters, p, lower[p]);
    problem.SetParameterUpperBound(parameters, p, upper[p]);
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
