#include "handpose/calib/point_kd_tree.h"

#include <algorithm>
#include <limits>
#include <string>

#include "handpose/core/error.h"

namespace handpose {

PointKdTree::PointKdTree(std::vector<Eigen::Vector3d> points, int leaf_size)
    : points_(std::move(points)), leaf_size_(leaf_size) {
  CheckInput(leaf_size >= 1, "PointKdTree", "leaf_size must be at least 1");
  CheckInput(points_.size() < static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()), "PointKdTree",
             "too many points (" + std::to_string(points_.size()) + ")");
  for (const Eigen::Vector3d& p : points_) CheckInput(p.allFinite(), "PointKdTree", "a point is not finite");
  order_.resize(points_.size());
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<std::int32_t>(i);
  nodes_.reserve(2 * points_.size() / static_cast<std::size_t>(leaf_size_) + 1);
  if (!points_.empty()) Build(0, static_cast<std::int32_t>(points_.size()));
}

std::int32_t PointKdTree::Build(std::int32_t begin, std::int32_t end) {
  const std::int32_t id = static_cast<std::int32_t>(nodes_.size());
  nodes_.push_back(Node{begin, end, -1, -1, 0, 0});
  if (end - begin <= leaf_size_) return id;
  Eigen::Vector3d low = points_[static_cast<std::size_t>(order_[static_cast<std::size_t>(begin)])];
  Eigen::Vector3d high = low;
  for (std::int32_t i = begin; i < end; ++i) {
    const Eigen::Vector3d& p = points_[static_cast<std::size_t>(order_[static_cast<std::size_t>(i)])];
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  int axis = 0;
  (high - low).maxCoeff(&axis);
  if (high(axis) == low(axis)) return id;  // all points equal: keep them in one leaf
  const std::int32_t middle = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                   [&](std::int32_t a, std::int32_t b) {
                     return points_[static_cast<std::size_t>(a)](axis) < points_[static_cast<std::size_t>(b)](axis);
                   });
  const double value = points_[static_cast<std::size_t>(order_[static_cast<std::size_t>(middle)])](axis);
  const std::int32_t left = Build(begin, middle);
  const std::int32_t right = Build(middle, end);
  Node& node = nodes_[static_cast<std::size_t>(id)];
  node.left = left;
  node.right = right;
  node.axis = axis;
  node.value = value;
  return id;
}

template <typename Bound, typename Visit>
void PointKdTree::Search(const Eigen::Vector3d& query, Bound bound, Visit visit) const {
  if (nodes_.empty()) return;
  // Depth-first with an explicit stack of (node, squared distance of its side to the query); a side
  // is skipped when it lies beyond bound(), the squared distance a point must beat.
  struct Pending {
    std::int32_t node;
    double squared_gap;
  };
  Pending stack[64];
  int top = 0;
  stack[top++] = {0, 0};
  while (top > 0) {
    const Pending pending = stack[--top];
    if (pending.squared_gap >= bound()) continue;
    const Node* node = &nodes_[static_cast<std::size_t>(pending.node)];
    while (node->left >= 0) {
      const double gap = query(node->axis) - node->value;
      const std::int32_t near = gap < 0 ? node->left : node->right;
      const std::int32_t far = gap < 0 ? node->right : node->left;
      if (gap * gap < bound()) stack[top++] = {far, gap * gap};
      node = &nodes_[static_cast<std::size_t>(near)];
    }
    for (std::int32_t i = node->begin; i < node->end; ++i) {
      const std::int32_t index = order_[static_cast<std::size_t>(i)];
      const double squared = (points_[static_cast<std::size_t>(index)] - query).squaredNorm();
      if (squared < bound()) visit(index, squared);
    }
  }
}

PointKdTree::Neighbor PointKdTree::Nearest(const Eigen::Vector3d& query, double max_distance) const {
  Neighbor best;
  double best_squared =
      max_distance < 0 ? std::numeric_limits<double>::infinity() : max_distance * max_distance;
  Search(
      query, [&] { return best_squared; },
      [&](std::int32_t index, double squared) {
        best_squared = squared;
        best.index = index;
        best.squared_distance = squared;
      });
  return best;
}

std::vector<PointKdTree::Neighbor> PointKdTree::KNearest(const Eigen::Vector3d& query, int k) const {
  CheckInput(k >= 1, "PointKdTree::KNearest", "k must be at least 1");
  std::vector<Neighbor> best;  // sorted, closest first
  best.reserve(static_cast<std::size_t>(k) + 1);
  Search(
      query,
      [&] { return static_cast<int>(best.size()) < k ? std::numeric_limits<double>::infinity() : best.back().squared_distance; },
      [&](std::int32_t index, double squared) {
        const Neighbor candidate{index, squared};
        best.insert(std::upper_bound(best.begin(), best.end(), candidate,
                                     [](const Neighbor& a, const Neighbor& b) { return a.squared_distance < b.squared_distance; }),
                    candidate);
        if (static_cast<int>(best.size()) > k) best.pop_back();
      });
  return best;
}

}  // namespace handpose
