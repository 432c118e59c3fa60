// PSO, PrPSO and Nelder-Mead on the standard test functions (tests/testing/optim_test_functions.h) at
// equal budgets; prints the markdown table of docs/results.md, "Optimisers". The swarm runs use the
// paper's settings (64 particles, up to 300 generations, c_p 2.8, c_g 1.3) and are averaged over
// seeds; Nelder-Mead (Gao-Han coefficients) is deterministic and gets the same number of evaluations.
// Usage: optim_comparison [seeds (default 10)]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "handpose/optim/nelder_mead.h"
#include "handpose/optim/parallel_batch_objective.h"
#include "handpose/optim/particle_swarm.h"
#include "testing/optim_test_functions.h"

namespace {

using handpose::testing::OptimTestFunction;

struct Mean {
  double value = 0;
  double seconds = 0;
};

Mean RunSwarm(const OptimTestFunction& f, int n, handpose::ParticleSwarmOptions options, int seeds) {
  const handpose::BatchObjective objective = handpose::SerialBatchObjective(f.value);
  Mean mean;
  for (int seed = 1; seed <= seeds; ++seed) {
    options.seed = static_cast<std::uint64_t>(seed);
    const auto begin = std::chrono::steady_clock::now();
    const handpose::ParticleSwarmResult result = handpose::MinimizeParticleSwarm(objective, f.Bounds(n), f.Start(n), options);
    mean.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    mean.value += result.value;
  }
  mean.value /= seeds;
  mean.seconds /= seeds;
  return mean;
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 10;
  if (seeds < 1) {
    std::fprintf(stderr, "usage: optim_comparison [seeds >= 1]\n");
    return 1;
  }
  const std::vector<OptimTestFunction> functions = {
      handpose::testing::SphereFunction(), handpose::testing::RosenbrockFunction(),
      handpose::testing::RastriginFunction(), handpose::testing::AckleyFunction(),
      handpose::testing::GriewankFunction()};
  const int dimensions[] = {10, 23, 42};
  handpose::ParticleSwarmOptions swarm;
  swarm.spread_tolerance = 0;  // every run spends the whole budget
  const std::int64_t budget = static_cast<std::int64_t>(swarm.swarm_size) * (swarm.max_generations + 1);

  std::printf(
      "| function | dim | budget (evaluations) | PSO mean best | PrPSO mean best | PrPSO (within bounds) mean best "
      "| Nelder-Mead |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const OptimTestFunction& f : functions) {
    for (const int n : dimensions) {
      handpose::ParticleSwarmOptions plain = swarm;
      plain.partial_randomization = 0;
      handpose::ParticleSwarmOptions decaying = swarm;
      handpose::ParticleSwarmOptions within = swarm;
      within.randomization_range = handpose::PartialRandomizationRange::kWithinBounds;
      const Mean pso = RunSwarm(f, n, plain, seeds);
      const Mean prpso = RunSwarm(f, n, decaying, seeds);
      const Mean prpso_bounds = RunSwarm(f, n, within, seeds);
      handpose::NelderMeadOptions nm;
      nm.adaptive = true;
      nm.max_evaluations = budget;
      nm.initial_step = 0.1 * (f.upper - f.lower);
      nm.x_tolerance = 0;
      nm.f_tolerance = 0;
      const handpose::NelderMeadResult simplex = handpose::MinimizeNelderMead(f.value, f.Bounds(n), f.Start(n), nm);
      std::printf("| %s | %d | %lld | %.3g | %.3g | %.3g | %.3g (%d restarts) |\n", f.name.c_str(), n,
                  static_cast<long long>(budget), pso.value, prpso.value, prpso_bounds.value, simplex.value,
                  simplex.restarts);
      std::fflush(stdout);
    }
  }

  // The solvers' own cost, with an objective that costs nothing (42 dimensions, the paper's swarm).
  const handpose::BatchObjective free = [](const Eigen::MatrixXd& points, Eigen::VectorXd& values) {
    values.setZero(points.cols());
  };
  const handpose::BoxBounds box = handpose::BoxBounds::Uniform(42, -1, 1);
  const auto begin = std::chrono::steady_clock::now();
  const handpose::ParticleSwarmResult run = handpose::MinimizeParticleSwarm(free, box, Eigen::VectorXd::Zero(42), swarm);
  const double swarm_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  const handpose::BatchObjective sphere = handpose::SerialBatchObjective(handpose::testing::Sphere);
  handpose::NelderMeadOptions nm;
  nm.max_evaluations = budget;
  nm.x_tolerance = nm.f_tolerance = 0;
  const auto nm_begin = std::chrono::steady_clock::now();
  const handpose::NelderMeadResult simplex =
      handpose::MinimizeNelderMeadBatch(sphere, box, Eigen::VectorXd::Constant(42, 0.5), nm);
  const double nm_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - nm_begin).count();
  std::printf("\nsolver overhead, 42 dimensions: PrPSO %.1f us a generation of 64 (%d generations); "
              "Nelder-Mead %.1f us an iteration (%d iterations, sphere objective included)\n",
              1e6 * swarm_seconds / run.generations, run.generations, 1e6 * nm_seconds / simplex.iterations,
              simplex.iterations);
  return 0;
}
