// Wraps a single-point objective into a batch objective whose columns are scored in parallel with
// core's ParallelFor. Every column writes only its own value, so the values (and so every solver that
// uses them) are identical for any thread count, provided the point objective itself is deterministic
// and safe to call from several threads at once. With options.num_threads = 1 the columns are scored
// in order on the calling thread.
#pragma once

#include "handpose/core/parallel_for.h"
#include "handpose/optim/objective.h"

namespace handpose {

BatchObjective ParallelBatchObjective(Objective objective, const ParallelOptions& options = {});

// The columns scored one after another on the calling thread (for objectives that are not thread-safe).
BatchObjective SerialBatchObjective(Objective objective);

}  // namespace handpose
