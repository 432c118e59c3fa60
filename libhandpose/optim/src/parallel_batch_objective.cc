#include "handpose/optim/parallel_batch_objective.h"

#include <utility>

#include "handpose/core/error.h"

namespace handpose {

BatchObjective ParallelBatchObjective(Objective objective, const ParallelOptions& options) {
  CheckInput(static_cast<bool>(objective), "ParallelBatchObjective", "the objective is empty");
  options.Check();
  return [objective = std::move(objective), options](const Eigen::MatrixXd& particles, Eigen::VectorXd& values) {
    values.resize(particles.cols());
    ParallelFor(
        0, particles.cols(),
        [&](std::int64_t begin, std::int64_t end) {
          for (std::int64_t i = begin; i < end; ++i) values[i] = objective(particles.col(i));
        },
        options);
  };
}

BatchObjective SerialBatchObjective(Objective objective) {
  CheckInput(static_cast<bool>(objective), "SerialBatchObjective", "the objective is empty");
  return [objective = std::move(objective)](const Eigen::MatrixXd& particles, Eigen::VectorXd& values) {
    values.resize(particles.cols());
    for (Eigen::Index i = 0; i < particles.cols(); ++i) values[i] = objective(particles.col(i));
  };
}

}  // namespace handpose
