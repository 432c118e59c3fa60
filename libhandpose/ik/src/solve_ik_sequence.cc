#include "handpose/ik/solve_ik_sequence.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "handpose/core/error.h"
#include "handpose/ik/initial_ik_pose.h"

namespace handpose {
namespace {

void CheckFrame(const std::vector<IkTarget>& targets, std::size_t f) {
  CheckInput(targets.size() >= 3, "SolveIkSequence",
             "frame " + std::to_string(f + 1) + " has " + std::to_string(targets.size()) + " targets, needs 3");
}

}  // namespace

void IkSequenceOptions::Check() const {
  solver.Check();
  scale_fit.Check();
  filter_options.Check();
  CheckInput(scale_frames >= 1, "IkSequenceOptions", "scale_frames must be >= 1");
  CheckInput(std::isfinite(scale) && scale > 0, "IkSequenceOptions", "scale must be positive");
}

double EstimateIkScale(const IkObjective& objective, const std::vector<std::vector<IkTarget>>& frames,
                       const IkSequenceOptions& options) {
  options.Check();
  CheckInput(!frames.empty(), "EstimateIkScale", "no frames");
  IkLevenbergMarquardtOptions fit = options.scale_fit;
  fit.fit_scale = true;
  fit.reduced = false;
  const double start_scale = std::clamp(options.scale, fit.min_scale, fit.max_scale);
  const std::size_t count = std::min(frames.size(), static_cast<std::size_t>(options.scale_frames));
  std::vector<double> scales(count);
  ParallelFor(
      0, static_cast<std::int64_t>(count),
      [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t f = begin; f < end; ++f) {
          const std::vector<IkTarget>& targets = frames[static_cast<std::size_t>(f)];
          CheckFrame(targets, static_cast<std::size_t>(f));
          const PoseCoefficients start = InitialIkPose(objective, targets, start_scale);
          scales[static_cast<std::size_t>(f)] =
              MinimizeIkLevenbergMarquardt(objective, targets, start, start_scale, fit).scale;
        }
      },
      options.solver.parallel);
  std::nth_element(scales.begin(), scales.begin() + static_cast<std::ptrdiff_t>(count / 2), scales.end());
  return scales[count / 2];
}

IkSequenceResult SolveIkSequence(const IkObjective& objective, const std::vector<std::vector<IkTarget>>& frames,
                                 const IkSequenceOptions& options, const ProgressCallback& progress) {
  options.Check();
  CheckInput(!frames.empty(), "SolveIkSequence", "no frames");
  IkSequenceResult result;
  result.scale = options.estimate_scale ? EstimateIkScale(objective, frames, options) : options.scale;
  IkSolver solver(objective, options.solver);
  ConstantVelocityFilter filter(kPoseCoefficientCount, options.filter_options);
  result.frames.resize(frames.size());
  PoseCoefficients previous = PoseCoefficients::Zero();
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const std::vector<IkTarget>& targets = frames[f];
    CheckFrame(targets, f);
    const PoseCoefficients start =
        options.temporal_start && f > 0 ? previous : InitialIkPose(objective, targets, result.scale);
    IkResult frame = solver.Solve(targets, start, result.scale, f);
    previous = frame.coefficients;
    if (options.filter) {
      filter.Update(frame.coefficients, frame.coefficients);
      frame.value = objective.Value(frame.coefficients, frame.scale, targets);
    }
    result.frames[f] = frame;
    if (progress) progress(static_cast<std::int64_t>(f + 1), static_cast<std::int64_t>(frames.size()));
  }
  return result;
}

}  // namespace handpose
