// The local solver of the IK: Ceres Levenberg-Marquardt on the residuals of IkObjective (the same
// function the swarm minimises), over the 23-DOF reduction or all 42 coefficients, optionally with the
// per-user scale, with the angles held inside their bounds (where Phi is zero). From a good start (the
// previous frame, or the swarm's best) it converges in a few iterations; from a bad one it stops in the
// nearest basin, which is why the IK compares it with, and chains it after, the swarm.
#pragma once

#include <vector>

#include "handpose/ik/ik_objective.h"

namespace handpose {

enum class IkLevenbergMarquardtBackend {
  // Ceres' Levenberg-Marquardt (trust region, bounds), a problem built per call.
  kCeres,
  // A small dense LM here (Nielsen's damping update, steps projected into the bounds, central
  // differences), without Ceres' per-call set-up; not for fit_scale (which uses Ceres).
  kDense,
};

struct IkLevenbergMarquardtOptions {
  IkLevenbergMarquardtBackend backend = IkLevenbergMarquardtBackend::kCeres;
  // Optimise the 23-DOF reduction (reduced_pose.h; removed coefficients keep the start's values)
  // instead of all 42 coefficients.
  bool reduced = true;
  // Also optimise the per-user scale, within [min_scale, max_scale].
  bool fit_scale = false;
  double min_scale = 0.6;
  double max_scale = 1.5;
  // Iteration budget (>= 1) and Ceres' relative function tolerance (> 0).
  int max_iterations = 30;
  // Jacobians by central differences of the double residuals (about 2 x 24 evaluations of the rig)
  // instead of automatic differentiation (one evaluation with 24- or 43-wide Jets, several times
  // slower here; docs/results.md, "Inverse kinematics").
  bool numeric_derivatives = true;
  double function_tolerance = 1e-8;

  void Check() const;
};

struct IkLevenbergMarquardtResult {
  PoseCoefficients coefficients = PoseCoefficients::Zero();
  double scale = 1.0;
  // IkObjective::Value at the result.
  double value = 0;
  int iterations = 0;
};

// Minimises objective from start (angles clamped into their bounds first) with the scale fixed at
// `scale` unless options.fit_scale. Deterministic (one thread).
IkLevenbergMarquardtResult MinimizeIkLevenbergMarquardt(const IkObjective& objective,
                                                        const std::vector<IkTarget>& targets,
                                                        const PoseCoefficients& start, double scale,
                                                        const IkLevenbergMarquardtOptions& options = {});

}  // namespace handpose
