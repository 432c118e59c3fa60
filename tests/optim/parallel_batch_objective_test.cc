#include "handpose/optim/parallel_batch_objective.h"

#include <gtest/gtest.h>

#include "handpose/core/error.h"
#include "testing/optim_test_functions.h"

namespace handpose {
namespace {

TEST(ParallelBatchObjective, ScoresEveryColumnTheSameForAnyThreadCount) {
  Eigen::MatrixXd points = Eigen::MatrixXd::Random(7, 101);
  Eigen::VectorXd serial, one, two;
  SerialBatchObjective(testing::Rastrigin)(points, serial);
  ParallelBatchObjective(testing::Rastrigin, {.num_threads = 1})(points, one);
  ParallelBatchObjective(testing::Rastrigin, {.num_threads = 2, .grain = 3})(points, two);
  ASSERT_EQ(serial.size(), 101);
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    EXPECT_EQ(serial[i], testing::Rastrigin(points.col(i)));
  }
  EXPECT_EQ(serial, one);
  EXPECT_EQ(serial, two);
}

TEST(ParallelBatchObjective, RejectsAnEmptyObjective) {
  EXPECT_THROW(ParallelBatchObjective(Objective{}), Error);
  EXPECT_THROW(SerialBatchObjective(Objective{}), Error);
  EXPECT_THROW(ParallelBatchObjective(testing::Sphere, {.num_threads = -1}), Error);
}

}  // namespace
}  // namespace handpose
