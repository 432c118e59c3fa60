#include "handpose/optim/nelder_mead.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "handpose/core/error.h"
#include "handpose/optim/parallel_batch_objective.h"
#include "testing/optim_test_functions.h"

namespace handpose {
namespace {

using testing::OptimTestFunction;

TEST(NelderMead, FindsTheSphereMinimumIn10And42Dimensions) {
  const OptimTestFunction f = testing::SphereFunction();
  for (const int n : {10, 42}) {
    NelderMeadOptions options;
    options.adaptive = true;
    options.initial_step = 1.0;
    options.max_evaluations = 60000;
    const NelderMeadResult result = MinimizeNelderMead(f.value, f.Bounds(n), f.Start(n), options);
    EXPECT_EQ(result.stop, NelderMeadStop::kConverged) << n;
    EXPECT_LT((result.x - f.Minimizer(n)).lpNorm<Eigen::Infinity>(), 1e-6) << n;
    EXPECT_LT(result.value, 1e-10) << n;
    EXPECT_LE(result.evaluations, options.max_evaluations) << n;
  }
}

TEST(NelderMead, FindsTheRosenbrockMinimumIn10Dimensions) {
  const OptimTestFunction f = testing::RosenbrockFunction();
  NelderMeadOptions options;
  options.adaptive = true;
  options.initial_step = 1.0;
  options.max_evaluations = 20000;
  const NelderMeadResult result = MinimizeNelderMead(f.value, f.Bounds(10), f.Start(10), options);
  EXPECT_EQ(result.stop, NelderMeadStop::kConverged);
  EXPECT_LT((result.x - f.Minimizer(10)).lpNorm<Eigen::Infinity>(), 1e-4);
  EXPECT_LT(result.value, 1e-8);
}

TEST(NelderMead, FortificationRescuesASimplexThatStallsOnRosenbrock) {
  // From this start and simplex, the classical method (no sufficient descent, no shape safeguard)
  // "converges" at a point that is not a minimum (the stall of McKinnon 1998); the safeguard rebuilds
  // the flattened simplex and reaches the minimum.
  const OptimTestFunction f = testing::RosenbrockFunction();
  NelderMeadOptions options;
  options.initial_step = 1.5;
  options.max_evaluations = 20000;
  NelderMeadOptions classical = options;
  classical.sufficient_decrease = 0;
  classical.min_volume = 0;
  const NelderMeadResult stalled = MinimizeNelderMead(f.value, f.Bounds(10), f.Start(10), classical);
  EXPECT_EQ(stalled.stop, NelderMeadStop::kConverged);
  EXPECT_GT(stalled.value, 1.0);
  const NelderMeadResult fortified = MinimizeNelderMead(f.value, f.Bounds(10), f.Start(10), options);
  EXPECT_EQ(fortified.stop, NelderMeadStop::kConverged);
  EXPECT_GE(fortified.restarts, 1);
  EXPECT_LT(fortified.value, 1e-8);
  EXPECT_LT((fortified.x - f.Minimizer(10)).lpNorm<Eigen::Infinity>(), 1e-4);
}

TEST(NelderMead, ClassicalCoefficientsFindTheRosenbrockMinimumIn4Dimensions) {
  const OptimTestFunction f = testing::RosenbrockFunction();
  NelderMeadOptions options;
  options.initial_step = 1.0;
  const NelderMeadResult result = MinimizeNelderMead(f.value, f.Bounds(4), f.Start(4), options);
  EXPECT_EQ(result.stop, NelderMeadStop::kConverged);
  EXPECT_LT((result.x - f.Minimizer(4)).lpNorm<Eigen::Infinity>(), 1e-4);
}

TEST(NelderMead, BatchFormMatchesThePointFormAndBatchesTheSimplex) {
  const OptimTestFunction f = testing::RosenbrockFunction();
  const int n = 6;
  std::vector<Eigen::Index> batch_sizes;
  const BatchObjective serial = SerialBatchObjective(f.value);
  const BatchObjective recording = [&](const Eigen::MatrixXd& points, Eigen::VectorXd& values) {
    batch_sizes.push_back(points.cols());
    serial(points, values);
  };
  NelderMeadOptions options;
  options.adaptive = true;
  options.max_evaluations = 5000;
  const NelderMeadResult point = MinimizeNelderMead(f.value, f.Bounds(n), f.Start(n), options);
  const NelderMeadResult batch = MinimizeNelderMeadBatch(recording, f.Bounds(n), f.Start(n), options);
  const NelderMeadResult parallel =
      MinimizeNelderMeadBatch(ParallelBatchObjective(f.value, {.num_threads = 2}), f.Bounds(n), f.Start(n), options);
  EXPECT_EQ(point.x, batch.x);
  EXPECT_EQ(point.value, batch.value);
  EXPECT_EQ(point.evaluations, batch.evaluations);
  EXPECT_EQ(batch.x, parallel.x);
  ASSERT_FALSE(batch_sizes.empty());
  EXPECT_EQ(batch_sizes[0], n + 1);
  std::int64_t total = 0;
  int full = 0;
  for (const Eigen::Index size : batch_sizes) {
    EXPECT_TRUE(size == 1 || size == n || size == n + 1) << size;
    total += size;
    full += size == n ? 1 : 0;
  }
  EXPECT_EQ(total, batch.evaluations);
  EXPECT_EQ(full, batch.shrinks + batch.restarts);
}

TEST(NelderMead, SpeculativeTrialsTakeTheSameStepsInOneBatchAnIteration) {
  const OptimTestFunction f = testing::RosenbrockFunction();
  const int n = 6;
  int batches_of_four = 0;
  const BatchObjective serial = SerialBatchObjective(f.value);
  const BatchObjective recording = [&](const Eigen::MatrixXd& points, Eigen::VectorXd& values) {
    EXPECT_TRUE(points.cols() == 4 || points.cols() == n || points.cols() == n + 1) << points.cols();
    batches_of_four += points.cols() == 4 ? 1 : 0;
    serial(points, values);
  };
  NelderMeadOptions options;
  options.adaptive = true;
  options.initial_step = 1.0;
  const NelderMeadResult sequential = MinimizeNelderMeadBatch(serial, f.Bounds(n), f.Start(n), options);
  options.speculative_trials = true;
  const NelderMeadResult speculative = MinimizeNelderMeadBatch(recording, f.Bounds(n), f.Start(n), options);
  EXPECT_EQ(sequential.x, speculative.x);
  EXPECT_EQ(sequential.iterations, speculative.iterations);
  EXPECT_EQ(sequential.shrinks, speculative.shrinks);
  EXPECT_EQ(batches_of_four, speculative.iterations);
  EXPECT_GT(speculative.evaluations, sequential.evaluations);
  EXPECT_EQ(speculative.stop, NelderMeadStop::kConverged);
}

TEST(NelderMead, StaysInTheBoundsAndFindsAMinimumOnABound) {
  // Minimum of the sphere outside [0.5, 3]^8: the corner at 0.5, reached through clipped trial points.
  const int n = 8;
  const BoxBounds bounds = BoxBounds::Uniform(n, 0.5, 3);
  bool all_inside = true;
  const Objective f = [&](const Eigen::Ref<const Eigen::VectorXd>& x) {
    all_inside = all_inside && bounds.Contains(x);
    return testing::Sphere(x);
  };
  NelderMeadOptions options;
  options.initial_step = 0.5;
  const NelderMeadResult result = MinimizeNelderMead(f, bounds, Eigen::VectorXd::Constant(n, 2.0), options);
  EXPECT_TRUE(all_inside);
  EXPECT_TRUE(bounds.Contains(result.x));
  EXPECT_LT((result.x - Eigen::VectorXd::Constant(n, 0.5)).lpNorm<Eigen::Infinity>(), 1e-6);
  // A simplex pressed against the bounds flattens; the shape safeguard rebuilds it.
  EXPECT_GT(result.restarts, 0);
}

TEST(NelderMead, AngularCoordinatesConvergeAcrossTheSeam) {
  BoxBounds bounds;
  bounds.lower = Eigen::Vector2d(-std::numbers::pi, -1);
  bounds.upper = Eigen::Vector2d(std::numbers::pi, 1);
  bounds.angular = {true, false};
  const double target = std::numbers::pi - 0.1;
  const Objective f = [&](const Eigen::Ref<const Eigen::VectorXd>& x) {
    return (1 - std::cos(x[0] - target)) + (x[1] - 0.2) * (x[1] - 0.2);
  };
  NelderMeadOptions options;
  options.initial_step = 0.1;
  const NelderMeadResult result = MinimizeNelderMead(f, bounds, Eigen::Vector2d(-std::numbers::pi + 0.2, 0), options);
  EXPECT_EQ(result.stop, NelderMeadStop::kConverged);
  EXPECT_TRUE(bounds.Contains(result.x));
  EXPECT_NEAR(bounds.Difference(0, result.x[0], target), 0, 1e-6);
  EXPECT_NEAR(result.x[1], 0.2, 1e-6);
}

TEST(NelderMead, StopsAtTheBudgetAndAtTheTarget) {
  const OptimTestFunction f = testing::RosenbrockFunction();
  const int n = 10;
  NelderMeadOptions options;
  options.max_evaluations = 300;
  const NelderMeadResult limited = MinimizeNelderMead(f.value, f.Bounds(n), f.Start(n), options);
  EXPECT_EQ(limited.stop, NelderMeadStop::kMaxEvaluations);
  EXPECT_GE(limited.evaluations, 300);
  EXPECT_LE(limited.evaluations, 300 + 2 * n + 2);
  EXPECT_STREQ(ToString(limited.stop), "max_evaluations");

  options.max_evaluations = 20000;
  options.target_value = 1.0;
  const NelderMeadResult target = MinimizeNelderMead(f.value, f.Bounds(n), f.Start(n), options);
  EXPECT_EQ(target.stop, NelderMeadStop::kTargetValue);
  EXPECT_LE(target.value, 1.0);
}

TEST(NelderMead, NanValuesAreNeverKept) {
  // NaN to the right of x_0 = 0.5, the sphere's minimum shifted to (-1, 0, 0).
  const Objective f = [](const Eigen::Ref<const Eigen::VectorXd>& x) {
    return x[0] > 0.5 ? std::nan("") : testing::Sphere(x + Eigen::Vector3d(1, 0, 0));
  };
  NelderMeadOptions options;
  options.initial_step = 0.5;
  const NelderMeadResult result = MinimizeNelderMead(f, BoxBounds::Uniform(3, -3, 3), Eigen::Vector3d(0.3, 1, 1), options);
  EXPECT_EQ(result.stop, NelderMeadStop::kConverged);
  EXPECT_FALSE(std::isnan(result.value));
  EXPECT_LT((result.x - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-6);
}

TEST(NelderMead, BadOptionsAndInputsAreErrors) {
  const OptimTestFunction f = testing::SphereFunction();
  const BoxBounds bounds = f.Bounds(3);
  const Eigen::VectorXd start = f.Start(3);
  const auto fails = [&](const NelderMeadOptions& options) {
    EXPECT_THROW(MinimizeNelderMead(f.value, bounds, start, options), Error);
  };
  NelderMeadOptions options;
  options.initial_step = 0;
  fails(options);
  options = {};
  options.initial_steps = Eigen::VectorXd::Ones(2);
  fails(options);
  options.initial_steps = Eigen::Vector3d(1, -1, 1);
  fails(options);
  options = {};
  options.max_evaluations = 3;  // < dimension + 1
  fails(options);
  options = {};
  options.contraction = 1;
  fails(options);
  options = {};
  options.shrink = 0;
  fails(options);
  options = {};
  options.expansion = 0.5;
  fails(options);
  options = {};
  options.min_volume = 1;
  fails(options);
  options = {};
  options.sufficient_decrease = -1;
  fails(options);
  options = {};
  options.x_tolerance = -1;
  fails(options);
  options = {};
  options.shape_check_interval = -1;
  fails(options);
  EXPECT_THROW(MinimizeNelderMead(f.value, bounds, f.Start(2)), Error);
  EXPECT_THROW(MinimizeNelderMead(Objective{}, bounds, start), Error);
  BoxBounds flat = bounds;
  flat.upper[1] = flat.lower[1];
  EXPECT_THROW(MinimizeNelderMead(f.value, flat, start), Error);
  const BatchObjective wrong = [](const Eigen::MatrixXd&, Eigen::VectorXd& values) { values.resize(1); };
  EXPECT_THROW(MinimizeNelderMeadBatch(wrong, bounds, start), Error);
}

}  // namespace
}  // namespace handpose
