#include "handpose/core/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "handpose/core/error.h"
#include "handpose/core/random.h"

namespace handpose {
namespace {

TEST(ParallelFor, VisitsEveryIndexExactlyOnce) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<std::atomic<int>> visits(1003);
    ParallelFor(
        0, 1003,
        [&](std::int64_t begin, std::int64_t end) {
          for (std::int64_t i = begin; i < end; ++i) visits[static_cast<std::size_t>(i)]++;
        },
        {threads, 7});
    for (const auto& v : visits) ASSERT_EQ(v.load(), 1) << threads << " threads";
  }
}

TEST(ParallelFor, EmptyRangeCallsNothing) {
  bool called = false;
  ParallelFor(5, 5, [&](std::int64_t, std::int64_t) { called = true; });
  EXPECT_FALSE(called);
}

TEST(ParallelFor, ExceptionsReachTheCaller) {
  EXPECT_THROW(ParallelFor(0, 100, [](std::int64_t, std::int64_t) { throw Error("bad frame"); }, {2, 1}), Error);
}

TEST(ParallelReduce, FloatingPointSumIsIdenticalForAnyThreadCount) {
  std::vector<double> values(100000);
  Rng rng(42);
  for (double& v : values) {
    const double mantissa = rng.Normal();
    v = mantissa * std::pow(10.0, rng.Uniform(-8, 8));
  }
  const auto sum_with = [&](int threads) {
    return ParallelReduce(
        std::int64_t{0}, static_cast<std::int64_t>(values.size()), 0.0,
        [&](std::int64_t begin, std::int64_t end) {
          double s = 0;
          for (std::int64_t i = begin; i < end; ++i) s += values[static_cast<std::size_t>(i)];
          return s;
        },
        [](double a, double b) { return a + b; }, ParallelOptions{threads, 997});
  };
  const double reference = sum_with(1);
  for (int threads : {2, 3, 4, 16}) EXPECT_EQ(sum_with(threads), reference) << threads << " threads";
}

TEST(ParallelOptions, RejectsNegativeCountsAndBadEnvironment) {
  EXPECT_THROW(ParallelFor(0, 2, [](std::int64_t, std::int64_t) {}, {-1, 0}), Error);
  ::setenv("HANDPOSE_NUM_THREADS", "two", 1);
  EXPECT_THROW(ResolveThreadCount(0), Error);
  ::setenv("HANDPOSE_NUM_THREADS", "3", 1);
  EXPECT_EQ(ResolveThreadCount(0), 3);
  ::unsetenv("HANDPOSE_NUM_THREADS");
  EXPECT_GE(ResolveThreadCount(0), 1);
  EXPECT_EQ(ResolveThreadCount(5), 5);
}

}  // namespace
}  // namespace handpose
