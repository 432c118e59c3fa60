#include "handpose/optim/nelder_mead.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "handpose/core/error.h"
#include "handpose/optim/parallel_batch_objective.h"

namespace handpose {
namespace {

constexpr const char* kContext = "MinimizeNelderMead";

struct Coefficients {
  double reflection, expansion, contraction, shrink;
};

Coefficients ChooseCoefficients(const NelderMeadOptions& options, int n) {
  if (!options.adaptive) return {options.reflection, options.expansion, options.contraction, options.shrink};
  // Gao & Han 2012.
  const double dimension = n;
  return {1.0, 1.0 + 2.0 / dimension, 0.75 - 1.0 / (2.0 * dimension), 1.0 - 1.0 / dimension};
}

void Score(const BatchObjective& objective, const Eigen::MatrixXd& points, Eigen::VectorXd& values) {
  objective(points, values);
  // (The message is built only on failure: the loops that call this allocate nothing.)
  if (values.size() != points.cols()) {
    throw Error(std::string(kContext) + ": the objective returned " + std::to_string(values.size()) +
                " values for " + std::to_string(points.cols()) + " points");
  }
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (std::isnan(values[i])) values[i] = std::numeric_limits<double>::infinity();
  }
}

// x + h in coordinate i if that stays in the box, else x - h, else the farther bound.
double StepInside(const BoxBounds& bounds, int i, double x, double h) {
  const double up = x + h;
  if (bounds.Project(i, up) == up) return up;
  const double down = x - h;
  if (bounds.Project(i, down) == down) return down;
  return bounds.upper[i] - x >= x - bounds.lower[i] ? bounds.upper[i] : bounds.lower[i];
}

}  // namespace

void NelderMeadOptions::Check() const {
  constexpr const char* context = "NelderMeadOptions";
  CheckInput(initial_step > 0 && std::isfinite(initial_step), context, "initial_step must be finite and > 0");
  for (Eigen::Index i = 0; i < initial_steps.size(); ++i) {
    CheckInput(initial_steps[i] > 0 && std::isfinite(initial_steps[i]), context,
               "initial_steps[" + std::to_string(i) + "] must be finite and > 0");
  }
  CheckInput(max_evaluations >= 2, context, "max_evaluations must be >= 2 (and >= dimension + 1)");
  CheckInput(x_tolerance >= 0 && std::isfinite(x_tolerance), context, "x_tolerance must be finite and >= 0");
  CheckInput(f_tolerance >= 0 && std::isfinite(f_tolerance), context, "f_tolerance must be finite and >= 0");
  CheckInput(!std::isnan(target_value), context, "target_value is NaN");
  CheckInput(reflection > 0 && std::isfinite(reflection), context, "reflection must be finite and > 0");
  CheckInput(expansion > 1 && std::isfinite(expansion), context, "expansion must be finite and > 1");
  CheckInput(contraction > 0 && contraction < 1, context, "contraction must lie in (0, 1)");
  CheckInput(shrink > 0 && shrink < 1, context, "shrink must lie in (0, 1)");
  CheckInput(sufficient_decrease >= 0 && std::isfinite(sufficient_decrease), context,
             "sufficient_decrease must be finite and >= 0");
  CheckInput(min_volume >= 0 && min_volume < 1, context, "min_volume must lie in [0, 1)");
  CheckInput(shape_check_interval >= 0, context, "shape_check_interval must be >= 0 (0 = the dimension)");
}

const char* ToString(NelderMeadStop stop) {
  switch (stop) {
    case NelderMeadStop::kConverged: return "converged";
    case NelderMeadStop::kMaxEvaluations: return "max_evaluations";
    case NelderMeadStop::kTargetValue: return "target_value";
  }
  return "unknown";
}

NelderMeadResult MinimizeNelderMead(const Objective& objective, const BoxBounds& bounds, const Eigen::VectorXd& start,
                                    const NelderMeadOptions& options) {
  CheckInput(static_cast<bool>(objective), kContext, "the objective is empty");
  return MinimizeNelderMeadBatch(SerialBatchObjective(objective), bounds, start, options);
}

NelderMeadResult MinimizeNelderMeadBatch(const BatchObjective& objective, const BoxBounds& bounds,
                                         const Eigen::VectorXd& start, const NelderMeadOptions& options) {
  options.Check();
  bounds.Check();
  bounds.CheckPoint(start, kContext);
  CheckInput(static_cast<bool>(objective), kContext, "the objective is empty");
  const int n = bounds.Dimension();
  for (int d = 0; d < n; ++d) {
    CheckInput(bounds.lower[d] < bounds.upper[d], kContext,
               "coordinate " + std::to_string(d) + " has lower == upper; a simplex cannot span it (leave it out)");
  }
  CheckInput(options.max_evaluations >= n + 1, kContext,
             "max_evaluations (" + std::to_string(options.max_evaluations) + ") is less than dimension + 1");
  CheckInput(options.initial_steps.size() == 0 || options.initial_steps.size() == n, kContext,
             "initial_steps has " + std::to_string(options.initial_steps.size()) + " entries but the bounds " +
                 std::to_string(n));
  const Eigen::VectorXd steps =
      options.initial_steps.size() == n ? options.initial_steps : Eigen::VectorXd::Constant(n, options.initial_step);
  const Eigen::VectorXd inverse_steps = steps.cwiseInverse();
  const Coefficients k = ChooseCoefficients(options, n);
  const int check_interval = options.shape_check_interval > 0 ? options.shape_check_interval : n;

  // Every buffer of the iteration loop, sized once.
  Eigen::MatrixXd vertices(n, n + 1);
  Eigen::VectorXd values(n + 1);
  Eigen::MatrixXd batch(n, n);
  Eigen::VectorXd batch_values(n);
  Eigen::MatrixXd trial(n, 1);
  Eigen::VectorXd trial_value(1);
  Eigen::MatrixXd trials(n, 4);
  Eigen::VectorXd trial_values(4);
  Eigen::VectorXd centroid(n);
  Eigen::VectorXd direction(n);
  Eigen::VectorXd candidate(n);
  Eigen::MatrixXd edges(n, n);
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(n);
  std::vector<int> order(static_cast<std::size_t>(n) + 1);
  std::vector<int> others(static_cast<std::size_t>(n));

  NelderMeadResult result;

  // The initial right-angled simplex, one batch.
  vertices.col(0) = start;
  bounds.Project(vertices.col(0));
  for (int i = 0; i < n; ++i) {
    vertices.col(i + 1) = vertices.col(0);
    vertices(i, i + 1) = StepInside(bounds, i, vertices(i, 0), steps[i]);
  }
  Score(objective, vertices, values);
  result.evaluations = n + 1;

  // Scaled distance of vertex i from vertex b, the largest of which is the diameter.
  const auto scaled_distance = [&](int i, int b) {
    double sum = 0;
    for (int d = 0; d < n; ++d) {
      const double z = bounds.Difference(d, vertices(d, i), vertices(d, b)) * inverse_steps[d];
      sum += z * z;
    }
    return std::sqrt(sum);
  };
  const auto diameter = [&](int b) {
    double largest = 0;
    for (int i = 0; i <= n; ++i) largest = std::max(largest, scaled_distance(i, b));
    return largest;
  };
  // Scores `trial` (one column) and returns its value.
  const auto score_trial = [&]() {
    Score(objective, trial, trial_value);
    ++result.evaluations;
    return trial_value[0];
  };
  // point = centroid + t (centroid - worst), projected.
  const auto make_trial = [&](double t, Eigen::Ref<Eigen::VectorXd> point) {
    for (int d = 0; d < n; ++d) point[d] = bounds.Project(d, centroid[d] + t * direction[d]);
  };
  // The four trial steps of an iteration: reflection, expansion, outside and inside contraction.
  const double step_factors[4] = {k.reflection, k.reflection * k.expansion, k.reflection * k.contraction,
                                  -k.contraction};
  // The vertices other than b, in index order.
  const auto collect_others = [&](int b) {
    int j = 0;
    for (int i = 0; i <= n; ++i) {
      if (i != b) others[static_cast<std::size_t>(j++)] = i;
    }
  };
  // Scores batch and writes it into the vertices listed in others.
  const auto replace_others = [&]() {
    Score(objective, batch, batch_values);
    result.evaluations += n;
    for (int j = 0; j < n; ++j) {
      const int i = others[static_cast<std::size_t>(j)];
      vertices.col(i) = batch.col(j);
      values[i] = batch_values[j];
    }
  };

  bool just_restarted = false;
  for (;;) {
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return values[a] < values[b] || (values[a] == values[b] && a < b);
    });
    const int best = order[0];
    const int worst = order[static_cast<std::size_t>(n)];
    const int second_worst = order[static_cast<std::size_t>(n) - 1];

    if (values[best] <= options.target_value) {
      result.stop = NelderMeadStop::kTargetValue;
      break;
    }
    if (values[worst] - values[best] <= options.f_tolerance) {
      double largest = 0;
      for (int i = 0; i <= n; ++i) {
        for (int d = 0; d < n; ++d) {
          largest = std::max(largest, std::abs(bounds.Difference(d, vertices(d, i), vertices(d, best))));
        }
      }
      if (largest <= options.x_tolerance) {
        result.stop = NelderMeadStop::kConverged;
        break;
      }
    }
    if (result.evaluations >= options.max_evaluations) {
      result.stop = NelderMeadStop::kMaxEvaluations;
      break;
    }
    ++result.iterations;

    const double size = diameter(best);
    const double required = values[worst] - options.sufficient_decrease * size * size;
    for (int d = 0; d < n; ++d) {
      double sum = 0;
      for (int i = 0; i <= n; ++i) {
        if (i != worst) sum += bounds.Difference(d, vertices(d, i), vertices(d, best));
      }
      centroid[d] = vertices(d, best) + sum / n;
      direction[d] = bounds.Difference(d, centroid[d], vertices(d, worst));
    }

    // Step 1: reflection, expansion or contraction; `kept` says whether one of them is a candidate.
    // Speculatively, all four trial points are scored in one batch up front; the decisions are the same.
    if (options.speculative_trials) {
      for (int j = 0; j < 4; ++j) make_trial(step_factors[j], trials.col(j));
      Score(objective, trials, trial_values);
      result.evaluations += 4;
    }
    const auto try_step = [&](int j) {
      if (options.speculative_trials) return trial_values[j];
      make_trial(step_factors[j], trial.col(0));
      return score_trial();
    };
    double candidate_value = 0;
    const auto keep = [&](int j, double value) {
      candidate = options.speculative_trials ? trials.col(j) : trial.col(0);
      candidate_value = value;
    };
    bool kept = false;
    bool expanded = false;
    bool contracted = false;
    const double reflected_value = try_step(0);
    if (reflected_value < values[best]) {
      keep(0, reflected_value);
      const double expanded_value = try_step(1);
      if (expanded_value < reflected_value) {
        keep(1, expanded_value);
        expanded = true;
      }
      kept = true;
    } else if (reflected_value < values[second_worst]) {
      keep(0, reflected_value);
      kept = true;
    } else if (reflected_value < values[worst]) {
      const double contracted_value = try_step(2);
      if (contracted_value <= reflected_value) {
        keep(2, contracted_value);
        kept = contracted = true;
      }
    } else {
      const double contracted_value = try_step(3);
      if (contracted_value < values[worst]) {
        keep(3, contracted_value);
        kept = contracted = true;
      }
    }

    // Step 2: sufficient descent, else shrink.
    if (kept && candidate_value <= required) {
      vertices.col(worst) = candidate;
      values[worst] = candidate_value;
      result.expansions += expanded ? 1 : 0;
      result.contractions += contracted ? 1 : 0;
    } else {
      collect_others(best);
      for (int j = 0; j < n; ++j) {
        const int i = others[static_cast<std::size_t>(j)];
        for (int d = 0; d < n; ++d) {
          batch(d, j) = bounds.Project(
              d, vertices(d, best) + k.shrink * bounds.Difference(d, vertices(d, i), vertices(d, best)));
        }
      }
      replace_others();
      ++result.shrinks;
    }

    // Step 3: the shape safeguard (not straight after a rebuild, whose shape the bounds may dictate).
    // A simplex shrunk to a point (diameter 0) is left to the convergence test.
    if (options.min_volume > 0 && !just_restarted && result.iterations % check_interval == 0) {
      int b = 0;
      for (int i = 1; i <= n; ++i) {
        if (values[i] < values[b]) b = i;
      }
      collect_others(b);
      const double current = diameter(b);
      double volume = 1;
      if (current > 0) {
        for (int j = 0; j < n; ++j) {
          const int i = others[static_cast<std::size_t>(j)];
          for (int d = 0; d < n; ++d) {
            edges(d, j) = bounds.Difference(d, vertices(d, i), vertices(d, b)) * inverse_steps[d] / current;
          }
        }
        lu.compute(edges);
        double log_sum = 0;
        for (int d = 0; d < n; ++d) log_sum += std::log(std::abs(lu.matrixLU()(d, d)));
        volume = std::exp(log_sum / n);
      }
      if (!(volume >= options.min_volume)) {
        for (int j = 0; j < n; ++j) {
          batch.col(j) = vertices.col(b);
          batch(j, j) = StepInside(bounds, j, vertices(j, b), current * steps[j]);
        }
        replace_others();
        ++result.restarts;
        just_restarted = true;
        continue;
      }
    }
    just_restarted = false;
  }

  int best = 0;
  for (int i = 1; i <= n; ++i) {
    if (values[i] < values[best]) best = i;
  }
  result.x = vertices.col(best);
  result.value = values[best];
  return result;
}

}  // namespace handpose
