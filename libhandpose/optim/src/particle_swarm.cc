#include "handpose/optim/particle_swarm.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "handpose/core/error.h"
#include "handpose/core/random.h"

namespace handpose {
namespace {

constexpr const char* kContext = "MinimizeParticleSwarm";

// Scores the columns of points; NaN becomes +infinity so that it is never the best.
void Score(const BatchObjective& objective, const Eigen::MatrixXd& points, Eigen::VectorXd& values) {
  objective(points, values);
  // (The message is built only on failure: the loops that call this allocate nothing.)
  if (values.size() != points.cols()) {
    throw Error(std::string(kContext) + ": the objective returned " + std::to_string(values.size()) +
                " values for " + std::to_string(points.cols()) + " particles");
  }
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (std::isnan(values[i])) values[i] = std::numeric_limits<double>::infinity();
  }
}

// Norm of the per-coordinate (max - min) over the columns.
double Spread(const Eigen::MatrixXd& positions) {
  double sum = 0;
  for (Eigen::Index d = 0; d < positions.rows(); ++d) {
    double low = positions(d, 0);
    double high = low;
    for (Eigen::Index i = 1; i < positions.cols(); ++i) {
      low = std::min(low, positions(d, i));
      high = std::max(high, positions(d, i));
    }
    sum += (high - low) * (high - low);
  }
  return std::sqrt(sum);
}

Eigen::VectorXd SearchRadius(const BoxBounds& bounds, const ParticleSwarmOptions& options) {
  const int n = bounds.Dimension();
  Eigen::VectorXd radius = options.search_radius;
  if (radius.size() == 0) {
    radius = options.radius_fraction * (bounds.upper - bounds.lower);
    for (int d = 0; d < n; ++d) {
      CheckInput(std::isfinite(radius[d]), kContext,
                 "coordinate " + std::to_string(d) +
                     " has an infinite bound: give ParticleSwarmOptions::search_radius explicitly");
    }
  }
  CheckInput(radius.size() == n, kContext,
             "search_radius has " + std::to_string(radius.size()) + " entries but the bounds " + std::to_string(n));
  for (int d = 0; d < n; ++d) {
    CheckInput(std::isfinite(radius[d]) && radius[d] >= 0, kContext,
               "search_radius[" + std::to_string(d) + "] must be finite and >= 0");
  }
  return radius;
}

}  // namespace

void ParticleSwarmOptions::Check() const {
  constexpr const char* context = "ParticleSwarmOptions";
  CheckInput(swarm_size >= 2, context, "swarm_size must be >= 2");
  CheckInput(max_generations >= 1, context, "max_generations must be >= 1");
  CheckInput(spread_tolerance >= 0 && std::isfinite(spread_tolerance), context,
             "spread_tolerance must be finite and >= 0");
  CheckInput(!std::isnan(target_value), context, "target_value is NaN");
  CheckInput(radius_fraction > 0 && std::isfinite(radius_fraction), context, "radius_fraction must be finite and > 0");
  CheckInput(initial_scatter > 0 && initial_scatter <= 1, context, "initial_scatter must be in (0, 1]");
  CheckInput(cognitive >= 0 && std::isfinite(cognitive), context, "cognitive must be finite and >= 0");
  CheckInput(social >= 0 && std::isfinite(social), context, "social must be finite and >= 0");
  CheckInput(constriction >= 0 && constriction < 1, context, "constriction must lie in [0, 1) (0 = from phi)");
  CheckInput(constriction > 0 || cognitive + social > 4, context,
             "cognitive + social must exceed 4 for Clerc's constriction factor (the paper: 2.8 + 1.3 = 4.1), "
             "or give constriction explicitly");
  CheckInput(partial_randomization == kOneOverDimension ||
                 (partial_randomization >= 0 && partial_randomization <= 1),
             context, "partial_randomization must lie in [0, 1] (or be kOneOverDimension)");
  CheckInput(randomization_final_scale > 0 && randomization_final_scale <= 1, context,
             "randomization_final_scale must lie in (0, 1]");
}

double ParticleSwarmOptions::Constriction() const {
  if (constriction > 0) return constriction;
  const double phi = cognitive + social;
  return 2.0 / std::abs(2.0 - phi - std::sqrt(phi * phi - 4.0 * phi));
}

const char* ToString(ParticleSwarmStop stop) {
  switch (stop) {
    case ParticleSwarmStop::kMaxGenerations: return "max_generations";
    case ParticleSwarmStop::kSpread: return "spread";
    case ParticleSwarmStop::kTargetValue: return "target_value";
  }
  return "unknown";
}

ParticleSwarmResult MinimizeParticleSwarm(const BatchObjective& objective, const BoxBounds& bounds,
                                          const Eigen::VectorXd& start, const ParticleSwarmOptions& options) {
  return MinimizeParticleSwarm(objective, bounds, start, Eigen::MatrixXd(start.size(), 0), options);
}

ParticleSwarmResult MinimizeParticleSwarm(const BatchObjective& objective, const BoxBounds& bounds,
                                          const Eigen::VectorXd& start, const Eigen::MatrixXd& other_starts,
                                          const ParticleSwarmOptions& options) {
  options.Check();
  bounds.Check();
  bounds.CheckPoint(start, kContext);
  CheckInput(static_cast<bool>(objective), kContext, "the objective is empty");
  const int n = bounds.Dimension();
  const int swarm = options.swarm_size;
  CheckInput(other_starts.rows() == n && other_starts.cols() < swarm, kContext,
             "other_starts must have one row a coordinate and fewer columns than the swarm has particles");
  for (Eigen::Index j = 0; j < other_starts.cols(); ++j) bounds.CheckPoint(other_starts.col(j), kContext);
  const int generations = options.max_generations;
  const Eigen::VectorXd radius = SearchRadius(bounds, options);
  const double randomization = options.partial_randomization == ParticleSwarmOptions::kOneOverDimension
                                   ? 1.0 / n
                                   : options.partial_randomization;
  const bool within_bounds = options.randomization_range == PartialRandomizationRange::kWithinBounds;
  if (randomization > 0 && within_bounds) {
    for (int d = 0; d < n; ++d) {
      CheckInput(std::isfinite(bounds.lower[d]) && std::isfinite(bounds.upper[d]), kContext,
                 "coordinate " + std::to_string(d) + " has an infinite bound, which kWithinBounds cannot draw from");
    }
  }
  const double kappa = options.Constriction();

  // Every buffer of the generation loop, sized once.
  Eigen::MatrixXd positions(n, swarm);
  Eigen::MatrixXd velocities(n, swarm);
  Eigen::MatrixXd personal_best(n, swarm);
  Eigen::VectorXd personal_value(swarm);
  Eigen::VectorXd values(swarm);
  std::vector<Rng> rngs;
  rngs.reserve(static_cast<std::size_t>(swarm));
  for (int i = 0; i < swarm; ++i) rngs.emplace_back(options.seed, static_cast<std::uint64_t>(i));

  ParticleSwarmResult result;
  result.best_values.reserve(static_cast<std::size_t>(generations) + 1);

  // The initial swarm.
  positions.col(0) = start;
  bounds.Project(positions.col(0));
  for (int i = 0; i < swarm; ++i) {
    Rng& rng = rngs[static_cast<std::size_t>(i)];
    for (int d = 0; d < n; ++d) {
      const double scatter = options.initial_scatter * radius[d];
      if (i > 0) positions(d, i) = bounds.Project(d, positions(d, 0) + rng.Uniform(-scatter, scatter));
      velocities(d, i) = rng.Uniform(-scatter, scatter);
    }
  }
  for (Eigen::Index j = 0; j < other_starts.cols(); ++j) {
    positions.col(j + 1) = other_starts.col(j);
    bounds.Project(positions.col(j + 1));
  }
  Score(objective, positions, values);
  result.evaluations = swarm;
  personal_best = positions;
  personal_value = values;
  int best_particle = 0;
  for (int i = 1; i < swarm; ++i) {
    if (personal_value[i] < personal_value[best_particle]) best_particle = i;
  }
  Eigen::VectorXd global_best = personal_best.col(best_particle);
  double global_value = personal_value[best_particle];
  result.best_values.push_back(global_value);
  result.spread = Spread(positions);
  result.stop = ParticleSwarmStop::kMaxGenerations;

  if (global_value <= options.target_value) {
    result.stop = ParticleSwarmStop::kTargetValue;
  } else {
    for (int generation = 1; generation <= generations; ++generation) {
      const double scale =
          generations == 1 ? 1.0
                           : std::pow(options.randomization_final_scale,
                                      static_cast<double>(generation - 1) / static_cast<double>(generations - 1));
      for (int i = 0; i < swarm; ++i) {
        Rng& rng = rngs[static_cast<std::size_t>(i)];
        for (int d = 0; d < n; ++d) {
          const double x = positions(d, i);
          const double r_p = rng.Uniform();
          const double r_g = rng.Uniform();
          double v = kappa * (velocities(d, i) + options.cognitive * r_p * bounds.Difference(d, personal_best(d, i), x) +
                              options.social * r_g * bounds.Difference(d, global_best[d], x));
          v = std::clamp(v, -radius[d], radius[d]);
          velocities(d, i) = v;
          positions(d, i) = bounds.Project(d, x + v);
        }
        if (randomization > 0 && i != best_particle) {
          for (int d = 0; d < n; ++d) {
            if (rng.Uniform() >= randomization) continue;
            const double r = scale * radius[d];
            positions(d, i) = within_bounds ? rng.Uniform(bounds.lower[d], bounds.upper[d])
                                            : bounds.Project(d, positions(d, i) + rng.Uniform(-r, r));
          }
        }
      }
      Score(objective, positions, values);
      result.evaluations += swarm;
      for (int i = 0; i < swarm; ++i) {
        if (values[i] < personal_value[i]) {
          personal_value[i] = values[i];
          personal_best.col(i) = positions.col(i);
          if (values[i] < global_value) {
            global_value = values[i];
            best_particle = i;
          }
        }
      }
      global_best = personal_best.col(best_particle);
      result.best_values.push_back(global_value);
      result.generations = generation;
      result.spread = Spread(positions);
      if (global_value <= options.target_value) {
        result.stop = ParticleSwarmStop::kTargetValue;
        break;
      }
      if (result.spread < options.spread_tolerance) {
        result.stop = ParticleSwarmStop::kSpread;
        break;
      }
    }
  }
  result.x = global_best;
  result.value = global_value;
  return result;
}

}  // namespace handpose
