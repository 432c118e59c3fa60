// Data-parallel loops over an index range on all cores (Intel TBB underneath), with results that do
// not depend on the number of threads:
//  - ParallelFor runs body on disjoint sub-ranges; as long as each index writes only its own output,
//    the result is the same for any thread count.
//  - ParallelReduce splits the range into fixed blocks of `grain` indices whatever the thread count,
//    reduces each block in index order and combines the block results in block order, so even
//    floating-point sums are bit-identical for 1 or 64 threads.
// A ParallelOptions::num_threads of 0 uses every core; 1 runs serially on the calling thread.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace handpose {

struct ParallelOptions {
  // Threads to use; 0 means all cores (or the limit set by the HANDPOSE_NUM_THREADS environment
  // variable when the caller sets none).
  int num_threads = 0;
  // Indices per task. For ParallelReduce this fixes the blocks and so the order of the sum; for
  // ParallelFor it only tunes overhead (0 picks a grain that gives each thread a few tasks).
  std::int64_t grain = 0;

  void Check() const;
};

// The thread count ParallelOptions{num_threads} resolves to on this machine.
int ResolveThreadCount(int num_threads);

// Calls body(begin, end) for disjoint sub-ranges covering [begin, end).
void ParallelFor(std::int64_t begin, std::int64_t end,
                 const std::function<void(std::int64_t begin, std::int64_t end)>& body,
                 const ParallelOptions& options = {});

// Reduces [begin, end): each block of options.grain indices (the last one may be shorter) becomes
// block_reduce(block_begin, block_end); the block results are combined left to right with combine,
// starting from identity.
template <typename T, typename BlockReduce, typename Combine>
T ParallelReduce(std::int64_t begin, std::int64_t end, T identity, BlockReduce block_reduce, Combine combine,
                 ParallelOptions options) {
  if (end <= begin) return identity;
  if (options.grain <= 0) options.grain = 1024;
  const std::int64_t grain = options.grain;
  const std::int64_t blocks = (end - begin + grain - 1) / grain;
  std::vector<T> partial(static_cast<std::size_t>(blocks), identity);
  ParallelOptions block_options = options;
  block_options.grain = 1;
  ParallelFor(
      0, blocks,
      [&](std::int64_t first_block, std::int64_t last_block) {
        for (std::int64_t b = first_block; b < last_block; ++b) {
          const std::int64_t block_begin = begin + b * grain;
          const std::int64_t block_end = block_begin + grain < end ? block_begin + grain : end;
          partial[static_cast<std::size_t>(b)] = block_reduce(block_begin, block_end);
        }
      },
      block_options);
  T result = identity;
  for (const T& value : partial) result = combine(result, value);
  return result;
}

}  // namespace handpose
