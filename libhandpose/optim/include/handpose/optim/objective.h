// The two shapes of objective the optimisers minimise.
//
// A BatchObjective scores many points in one call: particles is dimension x n, one point a column,
// and the call fills values (resized to n by the solver beforehand) with one value each. Model fitting
// renders the 64 particles of a swarm into one tiled framebuffer and reduces the 64 residuals on the
// GPU, so the solvers hand over a whole generation (or a whole simplex) at once. The call may run in
// parallel inside, but must give the same values for the same points (solvers are deterministic only
// if their objective is). NaN values are treated as +infinity (never the best).
//
// An Objective scores one point; ParallelBatchObjective (parallel_batch_objective.h) turns it into a
// BatchObjective that scores the columns in parallel.
#pragma once

#include <functional>

#include <Eigen/Core>

namespace handpose {

using Objective = std::function<double(const Eigen::Ref<const Eigen::VectorXd>& x)>;

using BatchObjective = std::function<void(const Eigen::MatrixXd& particles, Eigen::VectorXd& values)>;

}  // namespace handpose
