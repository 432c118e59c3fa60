#include "handpose/model/fit_keypoints.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>

#include "handpose/core/error.h"
#include "handpose/model/reduced_pose.h"

namespace handpose {
namespace {

struct KeypointResidual {
  const HandModel* model;
  std::vector<KeypointTarget> targets;
  // Set for 23-DOF fits: the parameters are a ReducedPose, the removed coefficients come from here.
  const PoseCoefficients* fixed = nullptr;

  template <typename T>
  bool operator()(const T* parameters, const T* scale, T* residuals) const {
    T expanded[kPoseCoefficientCount];
    const T* coefficients = parameters;
    if (fixed != nullptr) {
      ExpandReducedPose(parameters, *fixed, expanded);
      coefficients = expanded;
    }
    std::vector<RigidTransform<T>> joints;
    model->rig().Pose(coefficients, scale[0], joints);
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const Keypoint& keypoint = model->keypoints()[static_cast<std::size_t>(targets[i].keypoint)];
      const Eigen::Matrix<T, 3, 1> p = joints[static_cast<std::size_t>(keypoint.joint)] * keypoint.local.cast<T>();
      for (int c = 0; c < 3; ++c) residuals[3 * i + static_cast<std::size_t>(c)] = p[c] - T(targets[i].position[c]);
    }
    return true;
  }
};

// Rotation vector of a rotation matrix.
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd angle_axis(rotation);
  return angle_axis.axis() * angle_axis.angle();
}

}  // namespace

void KeypointFitOptions::Check() const {
  CheckInput(std::isfinite(scale) && scale > 0, "KeypointFitOptions", "scale must be positive");
  CheckInput(min_scale > 0 && min_scale <= scale && scale <= max_scale, "KeypointFitOptions",
             "scale must lie in [min_scale, max_scale]");
  CheckInput(max_iterations > 0, "KeypointFitOptions", "max_iterations must be positive");
}

PoseCoefficients AlignRestPose(const HandModel& model, const std::vector<KeypointTarget>& targets, double scale) {
  CheckInput(targets.size() >= 3, "AlignRestPose", "needs at least three targets");
  // Model keypoints at the rest pose with identity placement: q' = B s q.
  PoseCoefficients rest = PoseCoefficients::Zero();
  const std::vector<Eigen::Vector3d> model_points = model.KeypointPositions(rest, scale);
  // Prefer the palm (rigid with the hand frame); fall back to every target.
  std::vector<std::size_t> chosen;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    if (model.keypoints()[static_cast<std::size_t>(targets[i].keypoint)].group == "PALM") chosen.push_back(i);
  }
  if (chosen.size() < 3) {
    chosen.clear();
    for (std::size_t i = 0; i < targets.size(); ++i) chosen.push_back(i);
  }
  Eigen::Matrix3Xd source(3, static_cast<Eigen::Index>(chosen.size()));
  Eigen::Matrix3Xd destination(3, static_cast<Eigen::Index>(chosen.size()));
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    source.col(static_cast<Eigen::Index>(i)) = model_points[static_cast<std::size_t>(targets[chosen[i]].keypoint)];
    destination.col(static_cast<Eigen::Index>(i)) = targets[chosen[i]].position;
  }
  const Eigen::Matrix4d alignment = Eigen::umeyama(source, destination, false);
  PoseCoefficients coefficients = PoseCoefficients::Zero();
  coefficients.segment<3>(coeff::kPositionX) = alignment.block<3, 1>(0, 3);
  coefficients.segment<3>(coeff::kOrientationX) = RotationVector(alignment.block<3, 3>(0, 0));
  return coefficients;
}

KeypointFit FitKeypoints(const HandModel& model, const std::vector<KeypointTarget>& targets,
                         const std::optional<PoseCoefficients>& start, const KeypointFitOptions& options) {
  options.Check();
  CheckInput(!targets.empty(), "FitKeypoints", "no targets");
  for (const KeypointTarget& target : targets) {
    CheckInput(target.keypoint >= 0 && target.keypoint < static_cast<int>(model.keypoints().size()), "FitKeypoints",
               "target names a keypoint the model does not have");
    CheckInput(target.position.allFinite(), "FitKeypoints", "target positions must be finite");
  }
  KeypointFit fit;
  fit.scale = options.scale;
  fit.coefficients = start ? *start : AlignRestPose(model, targets, options.scale);
  CheckPoseCoefficients(fit.coefficients, "FitKeypoints start");

  // 42-DOF fits optimise the coefficients themselves; 23-DOF fits a ReducedPose expanded with the
  // removed coefficients held at the start's values.
  const PoseCoefficients fixed = fit.coefficients;
  ReducedPose reduced = ReducePose(fit.coefficients);
  double* parameters = options.reduced ? reduced.data() : fit.coefficients.data();
  const int parameter_count = options.reduced ? kReducedPoseCount : kPoseCoefficientCount;
  std::vector<int> parameter_to_coefficient(static_cast<std::size_t>(parameter_count));
  for (int p = 0; p < parameter_count; ++p) {
    parameter_to_coefficient[static_cast<std::size_t>(p)] = options.reduced ? ReducedPoseCoefficients()[static_cast<std::size_t>(p)] : p;
  }

  ceres::Problem problem;
  auto* residual = new KeypointResidual{&model, targets, options.reduced ? &fixed : nullptr};
  const int residual_count = static_cast<int>(3 * targets.size());
  ceres::CostFunction* cost = nullptr;
  if (options.reduced) {
    cost = new ceres::AutoDiffCostFunction<KeypointResidual, ceres::DYNAMIC, kReducedPoseCount, 1>(residual, residual_count);
  } else {
    cost = new ceres::AutoDiffCostFunction<KeypointResidual, ceres::DYNAMIC, kPoseCoefficientCount, 1>(residual, residual_count);
  }
  problem.AddResidualBlock(cost, nullptr, parameters, &fit.scale);
  if (options.bound_angles) {
    const auto& table = PoseCoefficientTable();
    for (int p = 0; p < parameter_count; ++p) {
      const int i = parameter_to_coefficient[static_cast<std::size_t>(p)];
      if (i < coeff::kWristTheta) continue;
      const CoefficientInfo& info = table[static_cast<std::size_t>(i)];
      parameters[p] = std::clamp(parameters[p], info.lower, info.upper);
      problem.SetParameterLowerBound(parameters, p, info.lower);
      problem.SetParameterUpperBound(parameters, p, info.upper);
    }
  }
  if (options.fit_scale) {
    problem.SetParameterLowerBound(&fit.scale, 0, options.min_scale);
    problem.SetParameterUpperBound(&fit.scale, 0, options.max_scale);
  } else {
    problem.SetParameterBlockConstant(&fit.scale);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  solver.function_tolerance = 1e-10;
  solver.parameter_tolerance = 1e-10;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  fit.iterations = static_cast<int>(summary.iterations.size());
  if (options.reduced) fit.coefficients = ExpandReducedPose(reduced, fixed);

  const std::vector<Eigen::Vector3d> fitted = model.KeypointPositions(fit.coefficients, fit.scale);
  double sum = 0, sum_squared = 0;
  for (const KeypointTarget& target : targets) {
    const double distance = (fitted[static_cast<std::size_t>(target.keypoint)] - target.position).norm();
    sum += distance;
    sum_squared += distance * distance;
  }
  fit.mean_error_mm = sum / static_cast<double>(targets.size());
  fit.rms_error_mm = std::sqrt(sum_squared / static_cast<double>(targets.size()));
  return fit;
}

}  // namespace handpose
