#include "handpose/core/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "handpose/core/error.h"

namespace handpose {
namespace {

int ThreadsFromEnvironment() {
  const char* text = std::getenv("HANDPOSE_NUM_THREADS");
  if (text == nullptr || *text == '\0') return 0;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*end != '\0' || value < 0 || value > 4096) {
    throw Error(std::string("HANDPOSE_NUM_THREADS='") + text + "' is not a thread count (0 = all cores)");
  }
  return static_cast<int>(value);
}

#ifdef HANDPOSE_PARALLEL_STD_THREADS
// The ThreadSanitizer build's ParallelFor: the same blocks of grain indices, handed out by an atomic
// counter to threads - 1 std::threads and the caller. TSan sees std::thread's start and join, which
// it cannot see inside Debian's uninstrumented libtbb.so (every body's captures would be reported).
void RunOnStdThreads(std::int64_t begin, std::int64_t end, std::int64_t grain, int threads,
                     const std::function<void(std::int64_t, std::int64_t)>& body) {
  std::atomic<std::int64_t> next{begin};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto work = [&] {
    try {
      for (std::int64_t first = next.fetch_add(grain); first < end; first = next.fetch_add(grain)) {
        body(first, std::min(end, first + grain));
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next.store(end);
    }
  };
  std::vector<std::thread> workers;
  workers.reserve(static_cast<std::size_t>(threads - 1));
  for (int t = 1; t < threads; ++t) workers.emplace_back(work);
  work();
  for (std::thread& worker : workers) worker.join();
  if (failure) std::rethrow_exception(failure);
}
#endif

}  // namespace

void ParallelOptions::Check() const {
  CheckInput(num_threads >= 0, "ParallelOptions", "num_threads must be >= 0 (0 = all cores)");
  CheckInput(grain >= 0, "ParallelOptions", "grain must be >= 0");
}

int ResolveThreadCount(int num_threads) {
  if (num_threads == 0) num_threads = ThreadsFromEnvironment();
  if (num_threads == 0) num_threads = tbb::this_task_arena::max_concurrency();
  return std::max(1, num_threads);
}

void ParallelFor(std::int64_t begin, std::int64_t end,
                 const std::function<void(std::int64_t begin, std::int64_t end)>& body,
                 const ParallelOptions& options) {
  options.Check();
  if (end <= begin) return;
  const int threads = ResolveThreadCount(options.num_threads);
  const std::int64_t count = end - begin;
  if (threads == 1 || count == 1) {
    body(begin, end);
    return;
  }
  const std::int64_t grain = options.grain > 0 ? options.grain : std::max<std::int64_t>(1, count / (4 * threads));
#ifdef HANDPOSE_PARALLEL_STD_THREADS
  RunOnStdThreads(begin, end, grain, threads, body);
#else
  const auto run = [&] {
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(begin, end, static_cast<std::size_t>(grain)),
                      [&](const tbb::blocked_range<std::int64_t>& range) { body(range.begin(), range.end()); });
  };
  if (threads == tbb::this_task_arena::max_concurrency()) {
    run();
  } else {
    tbb::task_arena arena(threads);
    arena.execute(run);
  }
#endif
}

}  // namespace handpose
