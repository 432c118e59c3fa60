#include "handpose/ik/ik_solver.h"

#include <chrono>
#include <cmath>

#include "handpose/core/error.h"
#include "handpose/core/random.h"
#include "handpose/ik/angle_bounds.h"
#include "handpose/model/reduced_pose.h"
#include "handpose/optim/particle_swarm.h"

namespace handpose {
namespace {

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

const char* ToString(IkMethod method) {
  switch (method) {
    case IkMethod::kSwarm: return "swarm";
    case IkMethod::kLevenbergMarquardt: return "lm";
    case IkMethod::kSwarmThenLevenbergMarquardt: return "swarm+lm";
    case IkMethod::kBetterOfBoth: return "both";
  }
  return "?";
}

IkMethod ParseIkMethod(const std::string& name) {
  for (IkMethod method : {IkMethod::kSwarm, IkMethod::kLevenbergMarquardt, IkMethod::kSwarmThenLevenbergMarquardt,
                          IkMethod::kBetterOfBoth}) {
    if (name == ToString(method)) return method;
  }
  throw Error("unknown IK method '" + name + "' (swarm, lm, swarm+lm, both)");
}

void IkSolverOptions::Check() const {
  constexpr const char* context = "IkSolverOptions";
  objective.Check();
  lm.Check();
  parallel.Check();
  CheckInput(swarm_size >= 2, context, "swarm_size must be >= 2");
  CheckInput(generations >= 1, context, "generations must be >= 1");
  CheckInput(partial_randomization == -1.0 || (partial_randomization >= 0 && partial_randomization <= 1), context,
             "partial_randomization must be in [0, 1] or -1 (1 / dimension)");
  for (double radius : {position_radius_mm, orientation_radius, angle_radius, position_range_mm, orientation_range}) {
    CheckInput(std::isfinite(radius) && radius > 0, context, "radii and ranges must be finite and > 0");
  }
  CheckInput(std::isfinite(bound_margin) && bound_margin >= 0, context, "bound_margin must be >= 0");
}

IkSolver::IkSolver(const IkObjective& objective, const IkSolverOptions& options)
    : objective_(&objective), options_(options), dimension_(options.reduced ? kReducedPoseCount : kPoseCoefficientCount) {
  options_.Check();
  options_.lm.reduced = options_.reduced && !options_.lm_all_coefficients;
  radius_.resize(dimension_);
  for (int d = 0; d < dimension_; ++d) {
    const int c = CoefficientOfParameter(options_.reduced, d);
    radius_[d] = c < coeff::kOrientationX  ? options_.position_radius_mm
                 : c < coeff::kWristTheta ? options_.orientation_radius
                                          : options_.angle_radius;
  }
  full_.assign(static_cast<std::size_t>(options_.swarm_size), PoseCoefficients::Zero());
  joints_.resize(static_cast<std::size_t>(options_.swarm_size));
  batch_ = [this](const Eigen::MatrixXd& particles, Eigen::VectorXd& values) { ScoreSwarm(particles, values); };
}

void IkSolver::Expand(const Eigen::Ref<const Eigen::VectorXd>& x, PoseCoefficients& full) const {
  if (options_.reduced) {
    ExpandReducedPose(x.data(), fixed_, full.data());
  } else {
    full = x;
  }
}

void IkSolver::ScoreSwarm(const Eigen::MatrixXd& particles, Eigen::VectorXd& values) {
  values.resize(particles.cols());
  if (static_cast<std::size_t>(particles.cols()) > full_.size()) {  // never with the swarm's own batches
    full_.resize(static_cast<std::size_t>(particles.cols()), PoseCoefficients::Zero());
    joints_.resize(static_cast<std::size_t>(particles.cols()));
  }
  ParallelFor(
      0, particles.cols(),
      [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t i = begin; i < end; ++i) {
          PoseCoefficients& full = full_[static_cast<std::size_t>(i)];
          Expand(particles.col(i), full);
          values[i] = objective_->Value(full, scale_, *targets_, joints_[static_cast<std::size_t>(i)]);
        }
      },
      options_.parallel);
}

BoxBounds IkSolver::SearchBounds(const PoseCoefficients& start) const {
  BoxBounds bounds;
  bounds.lower.resize(dimension_);
  bounds.upper.resize(dimension_);
  const auto& table = PoseCoefficientTable();
  for (int d = 0; d < dimension_; ++d) {
    const int c = CoefficientOfParameter(options_.reduced, d);
    if (c < coeff::kOrientationX) {
      bounds.lower[d] = start[c] - options_.position_range_mm;
      bounds.upper[d] = start[c] + options_.position_range_mm;
    } else if (c < coeff::kWristTheta) {
      bounds.lower[d] = start[c] - options_.orientation_range;
      bounds.upper[d] = start[c] + options_.orientation_range;
    } else {
      const CoefficientInfo& info = table[static_cast<std::size_t>(c)];
      bounds.lower[d] = info.lower - options_.bound_margin;
      bounds.upper[d] = info.upper + options_.bound_margin;
    }
  }
  return bounds;
}

IkResult IkSolver::Solve(const std::vector<IkTarget>& targets, const PoseCoefficients& start, double scale,
                         std::uint64_t frame) {
  CheckInput(!targets.empty(), "IkSolver", "no targets");
  CheckInput(std::isfinite(scale) && scale > 0, "IkSolver", "scale must be positive");
  CheckPoseCoefficients(start, "IkSolver start");
  IkResult result;
  result.scale = scale;
  const IkMethod method = options_.method;
  const bool run_swarm = method != IkMethod::kLevenbergMarquardt;
  const bool run_lm = method != IkMethod::kSwarm;

  PoseCoefficients swarm_best = start;
  if (run_swarm) {
    const auto begin = std::chrono::steady_clock::now();
    targets_ = &targets;
    fixed_ = start;
    scale_ = scale;
    ParticleSwarmOptions swarm;
    swarm.swarm_size = options_.swarm_size;
    swarm.max_generations = options_.generations;
    swarm.search_radius = radius_;
    swarm.partial_randomization = options_.partial_randomization;
    swarm.seed = Rng(options_.seed, frame).NextU64();
    const BoxBounds bounds = SearchBounds(start);
    Eigen::VectorXd x0(dimension_);
    if (options_.reduced) {
      x0 = ReducePose(start);
    } else {
      x0 = start;
    }
    const ParticleSwarmResult swarm_result = MinimizeParticleSwarm(batch_, bounds, x0, swarm);
    Expand(swarm_result.x, swarm_best);
    result.swarm_value = swarm_result.value;
    result.generations = swarm_result.generations;
    targets_ = nullptr;
    result.swarm_ms = MillisecondsSince(begin);
  }
  result.coefficients = swarm_best;
  result.value = result.swarm_value;
  if (run_lm) {
    const auto begin = std::chrono::steady_clock::now();
    const PoseCoefficients& lm_start = method == IkMethod::kBetterOfBoth || !run_swarm ? start : swarm_best;
    const IkLevenbergMarquardtResult lm =
        MinimizeIkLevenbergMarquardt(*objective_, targets, lm_start, scale, options_.lm);
    result.lm_value = lm.value;
    result.lm_iterations = lm.iterations;
    result.lm_ms = MillisecondsSince(begin);
    if (!run_swarm || !(lm.value >= result.value)) {
      result.coefficients = lm.coefficients;
      result.value = lm.value;
      result.kept_lm = true;
    }
  }
  return result;
}

}  // namespace handpose
