// IkSolver: the pose of one frame from its IK targets (paper section 6). The paper runs PrPSO on the
// 23-DOF reduction for fewer than 50 generations, starting from the previous frame's pose plus random
// particles, with the particles evaluated in parallel. handpose does that (optim's
// MinimizeParticleSwarm, the swarm scored with ParallelFor, one pose buffer a particle) and adds the
// local solver on the same objective (ik_levenberg_marquardt.h), as:
//   kSwarm                        PrPSO alone (the paper);
//   kLevenbergMarquardt           LM alone from the start;
//   kSwarmThenLevenbergMarquardt  PrPSO, then LM from its best (default; docs/results.md, "Inverse kinematics");
//   kBetterOfBoth                 PrPSO and LM from the start, keep the lower objective.
// The swarm searches the angles within their bounds widened by bound_margin (so Phi acts as a soft
// term there), positions within position_range_mm of the start and orientations within
// orientation_range of it; particle 0 is the start.
//
// Determinism: the swarm of frame f is seeded with (seed, f), the objective of each particle writes its
// own value from its own buffers, and LM runs on one thread, so a seed gives the same poses for any
// thread count. Scoring a particle allocates nothing (buffers are made at construction); a frame
// allocates a few small vectors (search box, swarm options) and whatever the optimisers and Ceres do.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "handpose/core/parallel_for.h"
#include "handpose/ik/ik_levenberg_marquardt.h"
#include "handpose/ik/ik_objective.h"
#include "handpose/optim/box_bounds.h"
#include "handpose/optim/objective.h"

namespace handpose {

enum class IkMethod { kSwarm, kLevenbergMarquardt, kSwarmThenLevenbergMarquardt, kBetterOfBoth };

const char* ToString(IkMethod method);
// "swarm", "lm", "swarm+lm", "both"; throws Error on another name.
IkMethod ParseIkMethod(const std::string& name);

struct IkSolverOptions {
  IkMethod method = IkMethod::kSwarmThenLevenbergMarquardt;
  // Search the 23-DOF reduction (true, the paper) or all 42 coefficients.
  bool reduced = true;
  // With `reduced`, let the local solver polish all 42 coefficients from the swarm's best: the
  // swarm's search stays small, and the coefficients the reduction ties together (synth's poses use
  // them) are fitted too.
  bool lm_all_coefficients = false;
  IkObjectiveOptions objective;
  // PrPSO: particles (>= 2), generations after the first (1..), the probability of re-drawing a
  // coordinate (ParticleSwarmOptions::kOneOverDimension = 1 / dimension).
  int swarm_size = 32;
  int generations = 40;
  double partial_randomization = -1.0;
  // Initial scatter and velocity limit of the swarm: position (mm), orientation (rotation-vector
  // units, rad) and joint angles (rad). > 0.
  double position_radius_mm = 10;
  double orientation_radius = 0.15;
  double angle_radius = 0.25;
  // Search box: the start's position +- position_range_mm, orientation +- orientation_range, angles
  // within their bounds widened by bound_margin (rad, >= 0).
  double position_range_mm = 100;
  double orientation_range = 1.0;
  double bound_margin = 0.05;
  // The local solver (its `reduced` is overridden by the fields above).
  IkLevenbergMarquardtOptions lm;
  // Threads that score the swarm.
  ParallelOptions parallel;
  std::uint64_t seed = 1;

  void Check() const;
};

struct IkResult {
  PoseCoefficients coefficients = PoseCoefficients::Zero();
  double scale = 1.0;
  // IkObjective::Value of the result, and of each solver's own result (NaN where it did not run).
  double value = 0;
  double swarm_value = std::numeric_limits<double>::quiet_NaN();
  double lm_value = std::numeric_limits<double>::quiet_NaN();
  int generations = 0;
  int lm_iterations = 0;
  // Whether the kept result is LM's.
  bool kept_lm = false;
  // Wall-clock time of the two solvers (ms).
  double swarm_ms = 0;
  double lm_ms = 0;
};

class IkSolver {
 public:
  // The objective (and its model) must outlive the solver.
  IkSolver(const IkObjective& objective, const IkSolverOptions& options);
  IkSolver(const IkSolver&) = delete;
  IkSolver& operator=(const IkSolver&) = delete;

  const IkSolverOptions& options() const { return options_; }

  // The pose of frame `frame` (seeds the swarm) from start, with the scale fixed.
  IkResult Solve(const std::vector<IkTarget>& targets, const PoseCoefficients& start, double scale,
                 std::uint64_t frame);

 private:
  void ScoreSwarm(const Eigen::MatrixXd& particles, Eigen::VectorXd& values);
  void Expand(const Eigen::Ref<const Eigen::VectorXd>& x, PoseCoefficients& full) const;
  BoxBounds SearchBounds(const PoseCoefficients& start) const;

  const IkObjective* objective_;
  IkSolverOptions options_;
  int dimension_;
  BatchObjective batch_;
  Eigen::VectorXd radius_;
  // State of the frame being solved, read by ScoreSwarm.
  const std::vector<IkTarget>* targets_ = nullptr;
  PoseCoefficients fixed_ = PoseCoefficients::Zero();
  double scale_ = 1.0;
  // One buffer a particle.
  std::vector<PoseCoefficients> full_;
  std::vector<std::vector<RigidTransform<double>>> joints_;
};

}  // namespace handpose
