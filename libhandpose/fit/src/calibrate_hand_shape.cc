#include "handpose/fit/calibrate_hand_shape.h"

#include <algorithm>
#include <chrono>
#include <limits>

#include "handpose/core/error.h"
#include "handpose/core/parallel_for.h"
#include "handpose/model/fit_keypoints.h"
#include "handpose/model/pose_coefficients.h"
#include "handpose/optim/parabola_vertex.h"

namespace handpose {
namespace {

// The shape as the shape step's coordinates: scale, the five finger length factors, thickness (mm).
constexpr int kShapeDimension = 2 + coeff::kFingerCount + 1;
constexpr int kThickness = kShapeDimension - 1;

Eigen::VectorXd ShapeToVector(const HandShape& shape) {
  Eigen::VectorXd x(kShapeDimension);
  x[0] = shape.scale;
  for (int f = 0; f <= coeff::kFingerCount; ++f) x[1 + f] = shape.finger_lengths.factor[static_cast<std::size_t>(f)];
  x[kThickness] = shape.thickness_offset_mm;
  return x;
}

HandShape VectorToShape(const Eigen::VectorXd& x) {
  HandShape shape;
  shape.scale = x[0];
  for (int f = 0; f <= coeff::kFingerCount; ++f) shape.finger_lengths.factor[static_cast<std::size_t>(f)] = x[1 + f];
  shape.thickness_offset_mm = x[kThickness];
  return shape;
}

// The hand's global pose (position, orientation, wrist: the coefficients that move it whole) of pose
// refitted by Nelder-Mead to the objective's frame, the fingers held; F of the result.
double RefitGlobalPose(FitObjective& objective, PoseCoefficients& pose, std::int64_t evaluations) {
  constexpr int kGlobal = coeff::kWristPhi + 1;
  if (evaluations <= kGlobal) return objective.EvaluateTerms(pose).total;
  const BatchObjective global = [&](const Eigen::MatrixXd& globals, Eigen::VectorXd& values) {
    Eigen::MatrixXd poses = pose.replicate(1, globals.cols());
    poses.topRows<kGlobal>() = globals;
    objective.Evaluate(poses, values);
  };
  BoxBounds bounds;
  bounds.lower = pose.head<kGlobal>();
  bounds.upper = pose.head<kGlobal>();
  Eigen::VectorXd steps(kGlobal);
  for (int i = 0; i < kGlobal; ++i) {
    const double reach = i <= coeff::kPositionZ ? 40.0 : 0.4;
    bounds.lower[i] -= reach;
    bounds.upper[i] += reach;
    steps[i] = i <= coeff::kPositionZ ? 4.0 : 0.04;
  }
  NelderMeadOptions simplex;
  simplex.max_evaluations = evaluations;
  simplex.initial_steps = steps;
  simplex.adaptive = true;
  simplex.speculative_trials = true;
  simplex.x_tolerance = 1e-3;
  simplex.f_tolerance = 1e-4;
  const NelderMeadResult result = MinimizeNelderMeadBatch(global, bounds, pose.head<kGlobal>(), simplex);
  pose.head<kGlobal>() = result.x;
  return result.value;
}

}  // namespace

HandShapeCalibrationOptions::HandShapeCalibrationOptions() {
  pose_step.global_generations = 0;
  pose_step.swarm.max_generations = 20;
  pose_step.simplex.max_evaluations = 300;
}

void HandShapeCalibrationOptions::Check() const {
  CheckInput(rounds >= 0, "HandShapeCalibrationOptions", "rounds must be >= 0");
  CheckInput(shape_evaluations == 0 || shape_evaluations >= kShapeDimension + 1, "HandShapeCalibrationOptions",
             "shape_evaluations must be 0 or at least " + std::to_string(kShapeDimension + 1));
  CheckInput(std::is_sorted(scale_steps.begin(), scale_steps.end()) && scale_step_shrink > 0 && scale_step_shrink <= 1 &&
                 global_refit_evaluations >= 0 && inverse_kinematics_iterations >= 1,
             "HandShapeCalibrationOptions",
             "scale_steps must be increasing, scale_step_shrink in (0, 1], global_refit_evaluations >= 0 and "
             "inverse_kinematics_iterations >= 1");
  CheckInput(min_scale >= 0.25 && max_scale <= 4 && min_scale < max_scale, "HandShapeCalibrationOptions",
             "the scale bounds must be ordered within [0.25, 4]");
  CheckInput(finger_length_range > 0 && finger_length_range <= 0.5, "HandShapeCalibrationOptions",
             "finger_length_range must lie in (0, 0.5]");
  CheckInput(max_thickness_mm > 0 && max_thickness_mm < 10, "HandShapeCalibrationOptions",
             "max_thickness_mm must lie in (0, 10)");
  CheckInput(scale_sigma > 0 && finger_length_sigma > 0 && thickness_sigma_mm > 0 && prior_weight >= 0,
             "HandShapeCalibrationOptions", "the prior's widths must be positive and its weight >= 0");
  pose_step.Check();
}

HandShapeCalibrationResult CalibrateHandShape(FitObjective& objective, const std::vector<CalibrationFrame>& frames,
                                              const HandShape& start, const HandShapeCalibrationOptions& options) {
  options.Check();
  start.Check();
  CheckInput(!frames.empty(), "shape calibration", "at least one frame is needed");
  const auto began = std::chrono::steady_clock::now();
  const std::int64_t evaluations_before = objective.evaluations();
  std::vector<std::vector<ObservedHand>> observed;
  for (const CalibrationFrame& frame : frames) observed.push_back(objective.ObserveFrame(frame.depth, frame.masks));

  // The estimated coordinates z (the others keep the start's values), their box, prior widths and
  // initial simplex steps.
  const Eigen::VectorXd x_start = ShapeToVector(start);
  std::vector<int> free = {0};
  if (options.estimate_finger_lengths) {
    for (int f = 0; f <= coeff::kFingerCount; ++f) free.push_back(1 + f);
  }
  if (options.estimate_thickness) free.push_back(kThickness);
  const auto n = static_cast<Eigen::Index>(free.size());
  BoxBounds bounds;
  bounds.lower.resize(n);
  bounds.upper.resize(n);
  Eigen::VectorXd sigma(n), steps(n), z_start(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const int i = free[static_cast<std::size_t>(j)];
    z_start[j] = x_start[i];
    if (i == 0) {
      bounds.lower[j] = options.min_scale;
      bounds.upper[j] = options.max_scale;
      sigma[j] = options.scale_sigma;
      steps[j] = 0.03;
    } else if (i == kThickness) {
      bounds.lower[j] = -options.max_thickness_mm;
      bounds.upper[j] = options.max_thickness_mm;
      sigma[j] = options.thickness_sigma_mm;
      steps[j] = 1.0;
    } else {
      bounds.lower[j] = 1 - options.finger_length_range;
      bounds.upper[j] = 1 + options.finger_length_range;
      sigma[j] = options.finger_length_sigma;
      steps[j] = 0.03;
    }
    // A start outside the box widens it.
    bounds.lower[j] = std::min(bounds.lower[j], z_start[j]);
    bounds.upper[j] = std::max(bounds.upper[j], z_start[j]);
  }
  const auto shape_of = [&](const Eigen::VectorXd& z) {
    Eigen::VectorXd x = x_start;
    for (Eigen::Index j = 0; j < n; ++j) x[free[static_cast<std::size_t>(j)]] = z[j];
    return VectorToShape(x);
  };
  const double prior_scale = options.prior_weight * static_cast<double>(frames.size());
  const auto prior = [&](const Eigen::VectorXd& z) { return prior_scale * (z - z_start).cwiseQuotient(sigma).squaredNorm(); };

  // The frames' poses and the shape they were fitted with. The depth holds a fitted hand's keypoints
  // where it sees them, not its pose: a longer finger fitted to the same depth curls more to put its
  // tip in the same place, a larger hand sits farther back. So a frame is scored under a new shape
  // at the pose that inverse kinematics finds for it, whose keypoints come nearest to where the fit
  // put them, and the depth judges the shape rather than the old shape's pose.
  std::vector<PoseCoefficients> poses;
  for (const CalibrationFrame& frame : frames) poses.push_back(frame.pose);
  std::vector<std::vector<KeypointTarget>> targets(frames.size());
  const auto keep_keypoints = [&] {  // of poses, at the objective's shape
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const std::vector<Eigen::Vector3d> keypoints = objective.model().KeypointPositions(poses[k], objective.shape().scale);
      targets[k].clear();
      for (std::size_t j = 0; j < keypoints.size(); ++j) targets[k].push_back({static_cast<int>(j), keypoints[j]});
    }
  };
  // Every frame's pose moved to the objective's current shape, the frames on all cores.
  std::vector<PoseCoefficients> moved(frames.size());
  const auto move_poses = [&] {
    KeypointFitOptions inverse_kinematics;
    inverse_kinematics.max_iterations = options.inverse_kinematics_iterations;
    inverse_kinematics.scale = objective.shape().scale;
    ParallelFor(0, static_cast<std::int64_t>(frames.size()), [&](std::int64_t begin, std::int64_t end) {
      for (std::int64_t k = begin; k < end; ++k) {
        const auto i = static_cast<std::size_t>(k);
        moved[i] = FitKeypoints(objective.model(), targets[i], poses[i], inverse_kinematics).coefficients;
      }
    });
  };
  // E of every column of shapes (the shape step's objective).
  const BatchObjective energy = [&](const Eigen::MatrixXd& shapes, Eigen::VectorXd& values) {
    values.resize(shapes.cols());
    for (Eigen::Index c = 0; c < shapes.cols(); ++c) {
      objective.SetShape(shape_of(shapes.col(c)));
      move_poses();
      values[c] = prior(shapes.col(c));
      for (std::size_t k = 0; k < frames.size(); ++k) {
        objective.SetFrame(observed[k]);
        values[c] += objective.EvaluateTerms(moved[k]).total;
      }
    }
  };
  // Takes shape z with each frame's pose at `at`.
  Eigen::VectorXd z = z_start;
  const auto take = [&](const Eigen::VectorXd& new_z, const std::vector<PoseCoefficients>& at) {
    z = new_z;
    objective.SetShape(shape_of(z));
    poses = at;
    keep_keypoints();
  };
  objective.SetShape(start);
  keep_keypoints();

  // The scale search: E at the current scale times 1 + each step, with every frame's global pose
  // refitted (the size and the distance of a hand trade off in the depth), the best refined by a
  // parabola through it and its neighbours. Returns the best scale's E.
  const auto search_scale = [&](double step_factor) {
    std::vector<double> scales, energies;
    std::vector<std::vector<PoseCoefficients>> refitted;
    const auto try_scale = [&](double scale) {
      Eigen::VectorXd candidate = z;
      candidate[0] = std::clamp(scale, bounds.lower[0], bounds.upper[0]);
      objective.SetShape(shape_of(candidate));
      move_poses();
      double e = prior(candidate);
      for (std::size_t k = 0; k < frames.size(); ++k) {
        objective.SetFrame(observed[k]);
        e += RefitGlobalPose(objective, moved[k], options.global_refit_evaluations);
      }
      scales.push_back(candidate[0]);
      energies.push_back(e);
      refitted.push_back(moved);
    };
    const double current = z[0];
    for (double step : options.scale_steps) try_scale(current * (1 + step_factor * step));
    std::size_t best = static_cast<std::size_t>(std::min_element(energies.begin(), energies.end()) - energies.begin());
    if (best > 0 && best + 1 < options.scale_steps.size()) {
      const std::optional<double> vertex =
          ParabolaVertex(scales[best], 0.5 * (scales[best + 1] - scales[best - 1]), energies[best - 1], energies[best],
                         energies[best + 1]);
      if (vertex) {
        try_scale(*vertex);
        if (energies.back() < energies[best]) best = energies.size() - 1;
      }
    }
    Eigen::VectorXd best_z = z;
    best_z[0] = scales[best];
    take(best_z, refitted[best]);
    return energies[best];
  };

  HandShapeCalibrationResult result;
  {
    Eigen::VectorXd value(1);
    energy(Eigen::MatrixXd(z), value);
    result.start_value = value[0];
  }
  NelderMeadOptions simplex;
  simplex.max_evaluations = options.shape_evaluations;
  simplex.initial_steps = steps;
  simplex.speculative_trials = true;
  simplex.x_tolerance = 1e-3;
  simplex.f_tolerance = 1e-3 * static_cast<double>(frames.size());
  // The pose step: each frame refitted with the current shape.
  const auto refit_poses = [&](int round) {
    for (std::size_t k = 0; k < frames.size(); ++k) {
      objective.SetFrame(observed[k]);
      objective.ClearTemporalAnchor();
      FitFrameOptions pose_step = options.pose_step;
      pose_step.swarm.seed = options.pose_step.swarm.seed ^ ((static_cast<std::uint64_t>(round) << 32) + k + 1);
      poses[k] = FitFrame(objective, poses[k], pose_step).pose;
    }
    keep_keypoints();
  };
  double step_factor = 1;
  result.value = result.start_value;
  for (int round = 0; round < options.rounds; ++round, step_factor *= options.scale_step_shrink) {
    if (!options.scale_steps.empty()) result.value = search_scale(step_factor);
    refit_poses(round);
  }
  if (options.shape_evaluations > 0) {
    const NelderMeadResult step = MinimizeNelderMeadBatch(energy, bounds, z, simplex);
    objective.SetShape(shape_of(step.x));
    move_poses();
    take(step.x, moved);
    result.value = step.value;
    if (options.pose_after_last) refit_poses(options.rounds);
  }
  result.shape = shape_of(z);
  objective.SetShape(result.shape);
  result.poses = poses;
  result.evaluations = objective.evaluations() - evaluations_before;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  return result;
}

std::vector<int> ChooseCalibrationFrames(const std::vector<PoseCoefficients>& poses, int count) {
  CheckInput(count >= 1, "shape calibration", "at least one frame must be chosen");
  const int n = static_cast<int>(poses.size());
  if (n <= count) {
    std::vector<int> all(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i;
    return all;
  }
  // Orientation in radians, the other angles in their ranges.
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(kPoseCoefficientCount);
  for (int i = coeff::kOrientationX; i < kPoseCoefficientCount; ++i) {
    const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(i)];
    weight[i] = i <= coeff::kOrientationZ ? 1.0 : 1.0 / (info.upper - info.lower);
  }
  std::vector<int> chosen = {0};
  std::vector<double> nearest(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  while (static_cast<int>(chosen.size()) < count) {
    const PoseCoefficients& last = poses[static_cast<std::size_t>(chosen.back())];
    int farthest = -1;
    double farthest_distance = -1;
    for (int i = 0; i < n; ++i) {
      double& d = nearest[static_cast<std::size_t>(i)];
      d = std::min(d, (poses[static_cast<std::size_t>(i)] - last).cwiseProduct(weight).squaredNorm());
      if (d > farthest_distance) {
        farthest_distance = d;
        farthest = i;
      }
    }
    chosen.push_back(farthest);
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

}  // namespace handpose
