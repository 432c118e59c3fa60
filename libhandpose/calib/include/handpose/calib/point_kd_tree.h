// A k-d tree over a fixed set of 3D points, for the nearest-neighbour queries of ICP.
//
// Calibration pairs every point of one camera's cloud with its nearest point of the reference cloud,
// tens of thousands of queries an iteration, so the reference cloud is indexed once. The tree splits
// at the median of the widest axis of each node's bounding box until a node holds at most
// leaf_size points; a query descends to the nearest leaf first and prunes every node farther than the
// best candidate (or than the query's maximum distance). Queries are const and may run in parallel.
// nanoflann would do the same; it is not installed here, and this is all ICP needs.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace handpose {

class PointKdTree {
 public:
  struct Neighbor {
    // Index into the points the tree was built from; -1 when none lies within the maximum distance.
    std::int64_t index = -1;
    double squared_distance = 0;
  };

  // Copies the points. leaf_size >= 1.
  explicit PointKdTree(std::vector<Eigen::Vector3d> points, int leaf_size = 12);

  // The nearest point to query strictly closer than max_distance (infinite by default).
  Neighbor Nearest(const Eigen::Vector3d& query, double max_distance = -1) const;

  // The k nearest points (closest first), fewer when there are fewer points.
  std::vector<Neighbor> KNearest(const Eigen::Vector3d& query, int k) const;

  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  std::int64_t size() const { return static_cast<std::int64_t>(points_.size()); }

 private:
  // The traversal both queries share: visit(index, squared distance) for every point nearer than
  // bound(), which the visitor may lower as it goes.
  template <typename Bound, typename Visit>
  void Search(const Eigen::Vector3d& query, Bound bound, Visit visit) const;

  struct Node {
    // Leaves: order_[begin, end). Inner nodes: children left and right, split plane axis = value.
    std::int32_t begin = 0, end = 0;
    std::int32_t left = -1, right = -1;
    std::int32_t axis = 0;
    double value = 0;
  };
  std::int32_t Build(std::int32_t begin, std::int32_t end);

  std::vector<Eigen::Vector3d> points_;
  std::vector<std::int32_t> order_;
  std::vector<Node> nodes_;
  int leaf_size_;
};

}  // namespace handpose
