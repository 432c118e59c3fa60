// The solvers' loops allocate nothing: a run with ten times the generations (or evaluations) makes
// exactly as many heap allocations as a short one. Allocations are counted by interposing malloc and
// friends (glibc's __libc_* underneath). Not built with HANDPOSE_SANITIZE: AddressSanitizer owns malloc.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "handpose/optim/nelder_mead.h"
#include "handpose/optim/parallel_batch_objective.h"
#include "handpose/optim/particle_swarm.h"
#include "testing/optim_test_functions.h"

namespace {
std::atomic<std::int64_t> allocations{0};
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
}

namespace handpose {
namespace {

template <typename Run>
std::int64_t AllocationsOf(Run run) {
  const std::int64_t before = allocations.load();
  run();
  return allocations.load() - before;
}

TEST(Allocations, ParticleSwarmAllocatesNothingPerGeneration) {
  const testing::OptimTestFunction f = testing::AckleyFunction();
  const BatchObjective objective = SerialBatchObjective(f.value);
  BoxBounds bounds = f.Bounds(12);
  bounds.angular.assign(12, false);
  bounds.angular[3] = true;
  bounds.lower[3] = -3.5;
  bounds.upper[3] = 3.5;
  for (const PartialRandomizationRange range :
       {PartialRandomizationRange::kDecayingRadius, PartialRandomizationRange::kWithinBounds}) {
    ParticleSwarmOptions options;
    options.spread_tolerance = 0;
    options.randomization_range = range;
    const auto run = [&](int generations) {
      options.max_generations = generations;
      return AllocationsOf([&] { MinimizeParticleSwarm(objective, bounds, f.Start(12), options); });
    };
    const std::int64_t short_run = run(10);
    EXPECT_GT(short_run, 0);  // the counter works
    EXPECT_EQ(run(100), short_run);
  }
}

TEST(Allocations, NelderMeadAllocatesNothingPerIteration) {
  const testing::OptimTestFunction f = testing::RosenbrockFunction();
  const BatchObjective objective = SerialBatchObjective(f.value);
  for (const bool speculative : {false, true}) {
    NelderMeadOptions options;
    options.speculative_trials = speculative;
    options.min_volume = 0.5;  // restarts often, so that rebuilds are counted too
    const auto run = [&](std::int64_t evaluations, int* restarts) {
      options.max_evaluations = evaluations;
      return AllocationsOf([&] {
        const NelderMeadResult result = MinimizeNelderMeadBatch(objective, f.Bounds(10), f.Start(10), options);
        EXPECT_EQ(result.stop, NelderMeadStop::kMaxEvaluations);
        *restarts = result.restarts;
      });
    };
    int short_restarts = 0, long_restarts = 0;
    const std::int64_t short_run = run(300, &short_restarts);
    EXPECT_EQ(run(3000, &long_restarts), short_run);
    EXPECT_GT(long_restarts, short_restarts);
  }
}

}  // namespace
}  // namespace handpose
