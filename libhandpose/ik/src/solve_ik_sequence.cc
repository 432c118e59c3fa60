#include "handpose/ik/solve_ik_sequence.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "handpose/core/error.h"
#include "handpose/ik/find_person_scales.h"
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
  people.Check();
}

double FitFreeIkScale(const IkObjective& objective, const std::vector<IkTarget>& targets,
                      const IkSequenceOptions& options) {
  IkLevenbergMarquardtOptions fit = options.scale_fit;
  fit.fit_scale = true;
  fit.reduced = false;
  const double start_scale = std::clamp(options.scale, fit.min_scale, fit.max_scale);
  const PoseCoefficients start = InitialIkPose(objective, targets, start_scale);
  return MinimizeIkLevenbergMarquardt(objective, targets, start, start_scale, fit).scale;
}

double EstimateIkScale(const IkObjective& objective, const std::vector<std::vector<IkTarget>>& frames,
                       const IkSequenceOptions& options) {
  options.Check();
  CheckInput(!frames.empty(), "EstimateIkScale", "no frames");
  const std::size_t count = std::min(frames.size(), static_cast<std::size_t>(options.scale_frames));
  std::vector<double> scales(count);
  ParallelFor(
      0, static_cast<std::int64_t>(count),
      [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t f = begin; f < end; ++f) {
          const std::vector<IkTarget>& targets = frames[static_cast<std::size_t>(f)];
          CheckFrame(targets, static_cast<std::size_t>(f));
          scales[static_cast<std::size_t>(f)] = FitFreeIkScale(objective, targets, options);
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
  for (std::size_t f = 0; f < frames.size(); ++f) CheckFrame(frames[f], f);
  if (!options.estimate_scale) {
    result.people = {{0, options.scale}};
  } else if (options.per_person_scale) {
    result.people = FindPersonScales(objective, frames, options);
  } else {
    result.people = {{0, EstimateIkScale(objective, frames, options)}};
  }
  result.scale = result.people.front().scale;
  std::size_t person = 0;
  IkSolver solver(objective, options.solver);
  ConstantVelocityFilter filter(kPoseCoefficientCount, options.filter_options);
  result.frames.resize(frames.size());
  PoseCoefficients previous = PoseCoefficients::Zero();
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const std::vector<IkTarget>& targets = frames[f];
    CheckFrame(targets, f);
    bool new_person = false;
    while (person + 1 < result.people.size() && static_cast<std::size_t>(result.people[person + 1].first_frame) <= f) {
      ++person;
      new_person = true;
    }
    const double scale = result.people[person].scale;
    const PoseCoefficients start =
        options.temporal_start && f > 0 && !new_person ? previous : InitialIkPose(objective, targets, scale);
    IkResult frame = solver.Solve(targets, start, scale, f);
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
