#include "handpose/calib/point_kd_tree.h"

#include <gtest/gtest.h>

#include <limits>

#include "handpose/core/random.h"

namespace handpose {
namespace {

std::vector<Eigen::Vector3d> RandomCloud(int n, Rng& rng) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p;
    p << rng.Uniform(-500, 500), rng.Uniform(-500, 500), rng.Uniform(0, 100);  // drawn in order
    points.push_back(p);
  }
  return points;
}

std::int64_t BruteNearest(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& q) {
  std::int64_t best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = (points[i] - q).squaredNorm();
    if (d < best_d) best_d = d, best = static_cast<std::int64_t>(i);
  }
  return best;
}

TEST(PointKdTree, NearestMatchesBruteForce) {
  Rng rng(7);
  const std::vector<Eigen::Vector3d> points = RandomCloud(3000, rng);
  const PointKdTree tree(points, 5);
  for (int i = 0; i < 300; ++i) {
    Eigen::Vector3d q;
    q << rng.Uniform(-600, 600), rng.Uniform(-600, 600), rng.Uniform(-50, 150);
    const auto found = tree.Nearest(q);
    ASSERT_EQ(found.index, BruteNearest(points, q));
    EXPECT_DOUBLE_EQ(found.squared_distance, (points[static_cast<std::size_t>(found.index)] - q).squaredNorm());
  }
}

TEST(PointKdTree, MaxDistanceAndEmptyTree) {
  const PointKdTree tree({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 0, 0)});
  EXPECT_EQ(tree.Nearest(Eigen::Vector3d(4, 0, 0), 5).index, 0);
  EXPECT_EQ(tree.Nearest(Eigen::Vector3d(4, 0, 0), 3.9).index, -1);
  const PointKdTree empty({});
  EXPECT_EQ(empty.Nearest(Eigen::Vector3d::Zero()).index, -1);
  EXPECT_TRUE(empty.KNearest(Eigen::Vector3d::Zero(), 3).empty());
}

TEST(PointKdTree, KNearestMatchesSorting) {
  Rng rng(8);
  const std::vector<Eigen::Vector3d> points = RandomCloud(2000, rng);
  const PointKdTree tree(points);
  for (int i = 0; i < 50; ++i) {
    Eigen::Vector3d q;
    q << rng.Uniform(-500, 500), rng.Uniform(-500, 500), rng.Uniform(0, 100);
    std::vector<double> all;
    for (const auto& p : points) all.push_back((p - q).squaredNorm());
    std::sort(all.begin(), all.end());
    const auto found = tree.KNearest(q, 10);
    ASSERT_EQ(found.size(), 10u);
    for (std::size_t j = 0; j < 10; ++j) EXPECT_DOUBLE_EQ(found[j].squared_distance, all[j]);
  }
}

TEST(PointKdTree, DuplicatePointsDoNotBreakTheTree) {
  std::vector<Eigen::Vector3d> points(500, Eigen::Vector3d(1, 2, 3));
  points.emplace_back(5, 5, 5);
  const PointKdTree tree(points, 2);
  EXPECT_EQ(tree.Nearest(Eigen::Vector3d(5, 5, 4.9)).index, 500);
  EXPECT_DOUBLE_EQ(tree.Nearest(Eigen::Vector3d(1, 2, 3)).squared_distance, 0);
}

}  // namespace
}  // namespace handpose
