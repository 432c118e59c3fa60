#include "handpose/optim/particle_swarm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "handpose/core/error.h"
#include "handpose/optim/parallel_batch_objective.h"
#include "testing/optim_test_functions.h"

namespace handpose {
namespace {

using testing::OptimTestFunction;

ParticleSwarmOptions Plain() {
  ParticleSwarmOptions options;
  options.partial_randomization = 0;
  return options;
}

// Mean best value over seeds 1..seeds, every run spending the whole budget of 64 x 301 evaluations.
double MeanBest(const OptimTestFunction& f, int n, ParticleSwarmOptions options, int seeds) {
  options.spread_tolerance = 0;
  double sum = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    options.seed = static_cast<std::uint64_t>(seed);
    const ParticleSwarmResult result = MinimizeParticleSwarm(SerialBatchObjective(f.value), f.Bounds(n), f.Start(n), options);
    EXPECT_EQ(result.evaluations, 64 * 301);
    sum += result.value;
  }
  return sum / seeds;
}

TEST(ParticleSwarm, ConstrictionFactorIsThePapersOrTheGivenOne) {
  EXPECT_NEAR(ParticleSwarmOptions().Constriction(), 0.7298, 1e-4);
  // The inertia-weight form of the published code's disabled branch: w = 0.7, C = 3.
  ParticleSwarmOptions inertia;
  inertia.constriction = 0.7;
  inertia.cognitive = inertia.social = 1.5 / 0.7;
  EXPECT_NO_THROW(inertia.Check());
  EXPECT_EQ(inertia.Constriction(), 0.7);
  inertia.cognitive = inertia.social = 1.0;  // phi < 4 is fine with an explicit factor
  EXPECT_NO_THROW(inertia.Check());
  inertia.constriction = 1.2;
  EXPECT_THROW(inertia.Check(), Error);
}

TEST(ParticleSwarm, PlainSwarmFindsTheSphereMinimumIn10Dimensions) {
  const OptimTestFunction f = testing::SphereFunction();
  const ParticleSwarmResult result = MinimizeParticleSwarm(SerialBatchObjective(f.value), f.Bounds(10), f.Start(10), Plain());
  EXPECT_LT(result.value, 1e-6);
  EXPECT_LT((result.x - f.Minimizer(10)).lpNorm<Eigen::Infinity>(), 1e-3);
  // Statistics.
  EXPECT_EQ(result.evaluations, 64 * (result.generations + 1));
  ASSERT_EQ(result.best_values.size(), static_cast<std::size_t>(result.generations) + 1);
  for (std::size_t g = 1; g < result.best_values.size(); ++g) EXPECT_LE(result.best_values[g], result.best_values[g - 1]);
  EXPECT_EQ(result.best_values.back(), result.value);
  EXPECT_EQ(result.value, f.value(result.x));
  if (result.stop == ParticleSwarmStop::kSpread) {
    EXPECT_LT(result.spread, 1e-3);
  } else {
    EXPECT_EQ(result.generations, 300);
  }
}

TEST(ParticleSwarm, PartialRandomizationStillConvergesOnTheSphere) {
  const OptimTestFunction f = testing::SphereFunction();
  const ParticleSwarmResult result = MinimizeParticleSwarm(SerialBatchObjective(f.value), f.Bounds(10), f.Start(10));
  EXPECT_LT(result.value, 1e-5);
}

TEST(ParticleSwarm, PrPsoReachesStatedValuesOnMultimodalFunctions) {
  // Means over 4 seeds at the paper's budget (64 particles, 300 generations); measured: Rastrigin 10-D
  // about 4, Ackley 23-D about 0.005, Griewank 23-D about 0.015 (docs/results.md, "Optimisers").
  EXPECT_LT(MeanBest(testing::RastriginFunction(), 10, {}, 4), 12.0);
  EXPECT_LT(MeanBest(testing::AckleyFunction(), 23, {}, 4), 0.05);
  EXPECT_LT(MeanBest(testing::GriewankFunction(), 23, {}, 4), 0.05);
}

TEST(ParticleSwarm, PrPsoBeatsThePlainSwarmOnMultimodalFunctionsAtEqualBudget) {
  // 42 dimensions (the hand model's): the plain swarm stagnates; measured means (8 seeds) Ackley 5.6
  // against 1.0, Griewank 23 against 0.02.
  for (const OptimTestFunction& f : {testing::AckleyFunction(), testing::GriewankFunction()}) {
    const double plain = MeanBest(f, 42, Plain(), 4);
    const double randomized = MeanBest(f, 42, {}, 4);
    EXPECT_LT(randomized, 0.5 * plain) << f.name;
  }
}

TEST(ParticleSwarm, SameSeedSameResultAndThreadCountDoesNotMatter) {
  const OptimTestFunction f = testing::AckleyFunction();
  ParticleSwarmOptions options;
  options.max_generations = 60;
  options.seed = 7;
  const ParticleSwarmResult one =
      MinimizeParticleSwarm(ParallelBatchObjective(f.value, {.num_threads = 1}), f.Bounds(12), f.Start(12), options);
  const ParticleSwarmResult two =
      MinimizeParticleSwarm(ParallelBatchObjective(f.value, {.num_threads = 2}), f.Bounds(12), f.Start(12), options);
  const ParticleSwarmResult again =
      MinimizeParticleSwarm(ParallelBatchObjective(f.value, {.num_threads = 2}), f.Bounds(12), f.Start(12), options);
  EXPECT_EQ(one.x, two.x);
  EXPECT_EQ(one.value, two.value);
  EXPECT_EQ(one.best_values, two.best_values);
  EXPECT_EQ(two.x, again.x);
  EXPECT_EQ(two.best_values, again.best_values);
  options.seed = 8;
  const ParticleSwarmResult other =
      MinimizeParticleSwarm(ParallelBatchObjective(f.value), f.Bounds(12), f.Start(12), options);
  EXPECT_NE(one.x, other.x);
}

TEST(ParticleSwarm, EveryParticleStaysInTheBoundsAndTheBestLandsOnTheBound) {
  // The sphere's minimum (0) lies outside [0.5, 3]^6: the best point is the corner at 0.5.
  const BoxBounds bounds = BoxBounds::Uniform(6, 0.5, 3);
  bool all_inside = true;
  std::int64_t scored = 0;
  const BatchObjective objective = [&](const Eigen::MatrixXd& particles, Eigen::VectorXd& values) {
    values.resize(particles.cols());
    for (Eigen::Index i = 0; i < particles.cols(); ++i) {
      all_inside = all_inside && bounds.Contains(particles.col(i));
      values[i] = testing::Sphere(particles.col(i));
    }
    scored += particles.cols();
  };
  for (const PartialRandomizationRange range :
       {PartialRandomizationRange::kDecayingRadius, PartialRandomizationRange::kWithinBounds}) {
    ParticleSwarmOptions options;
    options.randomization_range = range;
    options.partial_randomization = 0.3;
    options.max_generations = 100;
    const ParticleSwarmResult result = MinimizeParticleSwarm(objective, bounds, Eigen::VectorXd::Constant(6, 2.9), options);
    EXPECT_TRUE(all_inside);
    EXPECT_TRUE(bounds.Contains(result.x));
    EXPECT_LT((result.x - Eigen::VectorXd::Constant(6, 0.5)).norm(), 1e-3);
  }
  EXPECT_GT(scored, 0);
}

TEST(ParticleSwarm, AngularCoordinatesSearchAcrossTheSeam) {
  // Minimum at angle pi - 0.1 (and 0.2 in a second, ordinary coordinate), start at -pi + 0.2: across the
  // seam the minimum is 0.3 away, the long way 2 pi - 0.3.
  BoxBounds bounds;
  bounds.lower = Eigen::Vector2d(-std::numbers::pi, -1);
  bounds.upper = Eigen::Vector2d(std::numbers::pi, 1);
  bounds.angular = {true, false};
  const Objective f = [](const Eigen::Ref<const Eigen::VectorXd>& x) {
    return (1 - std::cos(x[0] - (std::numbers::pi - 0.1))) + (x[1] - 0.2) * (x[1] - 0.2);
  };
  ParticleSwarmOptions options;
  options.swarm_size = 16;
  options.search_radius = Eigen::Vector2d(0.5, 0.5);
  const ParticleSwarmResult result =
      MinimizeParticleSwarm(SerialBatchObjective(f), bounds, Eigen::Vector2d(-std::numbers::pi + 0.2, 0), options);
  EXPECT_TRUE(bounds.Contains(result.x));
  EXPECT_NEAR(bounds.Difference(0, result.x[0], std::numbers::pi - 0.1), 0, 1e-3);
  EXPECT_NEAR(result.x[1], 0.2, 1e-3);
}

TEST(ParticleSwarm, StopsAtTheTargetValue) {
  const OptimTestFunction f = testing::SphereFunction();
  ParticleSwarmOptions options;
  options.target_value = 1e-2;
  const ParticleSwarmResult result = MinimizeParticleSwarm(SerialBatchObjective(f.value), f.Bounds(5), f.Start(5), options);
  EXPECT_EQ(result.stop, ParticleSwarmStop::kTargetValue);
  EXPECT_LE(result.value, 1e-2);
  EXPECT_LT(result.generations, 300);
  EXPECT_STREQ(ToString(result.stop), "target_value");
}

TEST(ParticleSwarm, TheInitialSwarmLiesWithinTheInitialScatterOfTheStart) {
  const OptimTestFunction f = testing::SphereFunction();
  const BoxBounds bounds = f.Bounds(6);
  const Eigen::VectorXd start = Eigen::VectorXd::Constant(6, 0.5);
  // The largest distance of a first-call particle from the start, per coordinate, in radii.
  const auto initial_reach = [&](double scatter) {
    double reach = -1;
    const BatchObjective first_call = [&](const Eigen::MatrixXd& particles, Eigen::VectorXd& values) {
      if (reach < 0) reach = (particles.colwise() - start).cwiseAbs().maxCoeff();
      values = particles.colwise().squaredNorm().transpose();
    };
    ParticleSwarmOptions options;
    options.search_radius = Eigen::VectorXd::Ones(6);
    options.max_generations = 2;
    options.initial_scatter = scatter;
    MinimizeParticleSwarm(first_call, bounds, start, options);
    return reach;
  };
  EXPECT_LE(initial_reach(0.2), 0.2);
  EXPECT_GT(initial_reach(1.0), 0.5);
}

TEST(ParticleSwarm, OtherStartsAreParticlesOfTheFirstSwarm) {
  const OptimTestFunction f = testing::SphereFunction();
  const BoxBounds bounds = f.Bounds(6);
  const Eigen::VectorXd start = Eigen::VectorXd::Constant(6, 3.0);
  Eigen::MatrixXd guesses(6, 2);
  guesses.col(0) = Eigen::VectorXd::Zero(6);           // the optimum
  guesses.col(1) = Eigen::VectorXd::Constant(6, 99.0);  // outside the bounds: projected
  Eigen::MatrixXd first;
  const BatchObjective recording = [&](const Eigen::MatrixXd& particles, Eigen::VectorXd& values) {
    if (first.size() == 0) first = particles;
    values.resize(particles.cols());
    for (Eigen::Index i = 0; i < particles.cols(); ++i) values[i] = f.value(particles.col(i));
  };
  ParticleSwarmOptions options;
  options.search_radius = Eigen::VectorXd::Constant(6, 0.5);
  options.max_generations = 1;
  const ParticleSwarmResult result = MinimizeParticleSwarm(recording, bounds, start, guesses, options);
  EXPECT_EQ(first.col(0), start);
  EXPECT_EQ(first.col(1), guesses.col(0));
  EXPECT_EQ(first.col(2), bounds.upper);
  EXPECT_EQ(result.best_values[0], 0.0);  // the guess at the optimum is the best of the first swarm
  // Without the guesses, a swarm scattered 0.5 around (3, ..., 3) sees nothing below 6 x 2.5^2.
  first.resize(0, 0);
  EXPECT_GT(MinimizeParticleSwarm(recording, bounds, start, options).best_values[0], 37.0);
  // As many guesses as particles leaves no room for the start.
  EXPECT_THROW(MinimizeParticleSwarm(recording, bounds, start, Eigen::MatrixXd::Zero(6, 64), options), Error);
  EXPECT_THROW(MinimizeParticleSwarm(recording, bounds, start, Eigen::MatrixXd::Zero(5, 1), options), Error);
}

TEST(ParticleSwarm, BadOptionsAndInputsAreErrors) {
  const OptimTestFunction f = testing::SphereFunction();
  const BatchObjective objective = SerialBatchObjective(f.value);
  const BoxBounds bounds = f.Bounds(4);
  const Eigen::VectorXd start = f.Start(4);
  const auto fails = [&](const ParticleSwarmOptions& options) {
    EXPECT_THROW(MinimizeParticleSwarm(objective, bounds, start, options), Error);
  };
  ParticleSwarmOptions options;
  options.swarm_size = 1;
  fails(options);
  options = {};
  options.max_generations = 0;
  fails(options);
  options = {};
  options.social = 1.0;  // phi = 3.8 < 4
  fails(options);
  options = {};
  options.partial_randomization = 1.5;
  fails(options);
  options = {};
  options.randomization_final_scale = 0;
  fails(options);
  options = {};
  options.initial_scatter = 0;
  fails(options);
  options.initial_scatter = 1.5;
  fails(options);
  options = {};
  options.search_radius = Eigen::VectorXd::Ones(3);
  fails(options);
  options.search_radius = Eigen::VectorXd::Constant(4, -1);
  fails(options);
  try {
    options = {};
    options.swarm_size = 0;
    options.Check();
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("swarm_size"), std::string::npos) << e.what();
  }
  // Inputs.
  EXPECT_THROW(MinimizeParticleSwarm(objective, bounds, f.Start(3)), Error);
  EXPECT_THROW(MinimizeParticleSwarm(BatchObjective{}, bounds, start), Error);
  BoxBounds open = bounds;
  open.upper[2] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(MinimizeParticleSwarm(objective, open, start), Error);  // no radius for coordinate 2
  const BatchObjective short_answer = [](const Eigen::MatrixXd&, Eigen::VectorXd& values) { values.resize(3); };
  EXPECT_THROW(MinimizeParticleSwarm(short_answer, bounds, start), Error);
}

TEST(ParticleSwarm, NanValuesAreNeverTheBest) {
  const BatchObjective objective = [](const Eigen::MatrixXd& particles, Eigen::VectorXd& values) {
    values.resize(particles.cols());
    for (Eigen::Index i = 0; i < particles.cols(); ++i) {
      values[i] = particles(0, i) > 0 ? std::nan("") : testing::Sphere(particles.col(i) + Eigen::Vector2d(1, 0));
    }
  };
  ParticleSwarmOptions options;
  options.max_generations = 100;
  const ParticleSwarmResult result =
      MinimizeParticleSwarm(objective, BoxBounds::Uniform(2, -2, 2), Eigen::Vector2d(-0.5, 0.5), options);
  EXPECT_FALSE(std::isnan(result.value));
  EXPECT_NEAR(result.x[0], -1, 1e-3);
}

}  // namespace
}  // namespace handpose
