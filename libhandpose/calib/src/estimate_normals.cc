#include "handpose/calib/estimate_normals.h"

#include <Eigen/Eigenvalues>

#include "handpose/core/error.h"
#include "handpose/core/parallel_for.h"

namespace handpose {

std::vector<Eigen::Vector3d> EstimateNormals(const PointKdTree& tree, int k, int num_threads) {
  CheckInput(k >= 3, "EstimateNormals", "k must be at least 3");
  CheckInput(num_threads >= 0, "EstimateNormals", "num_threads must be non-negative");
  const std::vector<Eigen::Vector3d>& points = tree.points();
  std::vector<Eigen::Vector3d> normals(points.size(), Eigen::Vector3d::Zero());
  ParallelFor(
      0, tree.size(),
      [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t i = begin; i < end; ++i) {
          const Eigen::Vector3d& point = points[static_cast<std::size_t>(i)];
          const std::vector<PointKdTree::Neighbor> neighbors = tree.KNearest(point, k);
          Eigen::Vector3d mean = Eigen::Vector3d::Zero();
          for (const auto& neighbor : neighbors) mean += points[static_cast<std::size_t>(neighbor.index)];
          mean /= static_cast<double>(neighbors.size());
          Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
          for (const auto& neighbor : neighbors) {
            const Eigen::Vector3d d = points[static_cast<std::size_t>(neighbor.index)] - mean;
            covariance += d * d.transpose();
          }
          const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
          Eigen::Vector3d normal = eigen.eigenvectors().col(0);
          if (normal.dot(point) > 0) normal = -normal;
          normals[static_cast<std::size_t>(i)] = normal;
        }
      },
      ParallelOptions{num_threads, 256});
  return normals;
}

}  // namespace handpose
