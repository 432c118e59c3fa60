#include "handpose/calib/align_point_clouds.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Cholesky>

#include "handpose/calib/absolute_orientation.h"
#include "handpose/core/error.h"
#include "handpose/core/parallel_for.h"

namespace handpose {
namespace {

struct Pair {
  double squared_distance;
  std::int64_t source;
  std::int64_t target;
};

// Pairs every moved source point with its nearest target point within max_distance, then keeps the
// closest trim_fraction of them (ties broken by source index, so the choice is deterministic).
std::vector<Pair> MatchAndTrim(const std::vector<Eigen::Vector3d>& moved, const PointKdTree& target,
                               double max_distance, double trim_fraction, int num_threads,
                               std::int64_t* within_distance) {
  std::vector<PointKdTree::Neighbor> neighbors(moved.size());
  ParallelFor(
      0, static_cast<std::int64_t>(moved.size()),
      [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t i = begin; i < end; ++i) {
          neighbors[static_cast<std::size_t>(i)] = target.Nearest(moved[static_cast<std::size_t>(i)], max_distance);
        }
      },
      ParallelOptions{num_threads, 256});
  std::vector<Pair> pairs;
  pairs.reserve(moved.size());
  for (std::size_t i = 0; i < neighbors.size(); ++i) {
    if (neighbors[i].index >= 0) {
      pairs.push_back({neighbors[i].squared_distance, static_cast<std::int64_t>(i), neighbors[i].index});
    }
  }
  *within_distance = static_cast<std::int64_t>(pairs.size());
  const auto keep = static_cast<std::size_t>(std::ceil(trim_fraction * static_cast<double>(pairs.size())));
  if (keep < pairs.size()) {
    const auto closer = [](const Pair& a, const Pair& b) {
      return a.squared_distance < b.squared_distance || (a.squared_distance == b.squared_distance && a.source < b.source);
    };
    std::nth_element(pairs.begin(), pairs.begin() + static_cast<std::ptrdiff_t>(keep), pairs.end(), closer);
    pairs.resize(keep);
    std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.source < b.source; });
  }
  return pairs;
}

double RmsOf(const std::vector<Pair>& pairs) {
  double sum = 0;
  for (const Pair& pair : pairs) sum += pair.squared_distance;
  return pairs.empty() ? 0 : std::sqrt(sum / static_cast<double>(pairs.size()));
}

// The weight of a pair: 1, or with depth weighting the inverse of the summed depth variances of its two
// points, sigma^2 ~ z^4 (structured-light noise grows with z^2), scaled so that z = 1 m weighs 1 / 2.
double PairWeight(const std::vector<Eigen::Vector3d>& source, const PointKdTree& target, const Pair& pair,
                  bool depth_weighting) {
  if (!depth_weighting) return 1;
  const double zs = source[static_cast<std::size_t>(pair.source)].z() / 1000;
  const double zt = target.points()[static_cast<std::size_t>(pair.target)].z() / 1000;
  return 1 / (zs * zs * zs * zs + zt * zt * zt * zt);
}

// Horn's closed form on the pairs; with normals, each target replaced by the foot of its source point
// p on the tangent plane of the target point q, p + ((q - p) . n) n.
Eigen::Isometry3d HornUpdate(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& moved,
                             const PointKdTree& target, const std::vector<Eigen::Vector3d>* normals,
                             const std::vector<Pair>& pairs, const IcpOptions& options) {
  const auto count = static_cast<Eigen::Index>(pairs.size());
  Eigen::Matrix3Xd p(3, count), q(3, count), n(3, count);
  Eigen::VectorXd w(count);
  for (Eigen::Index i = 0; i < count; ++i) {
    const Pair& pair = pairs[static_cast<std::size_t>(i)];
    w(i) = PairWeight(source, target, pair, options.depth_weighting);
    p.col(i) = moved[static_cast<std::size_t>(pair.source)];
    q.col(i) = target.points()[static_cast<std::size_t>(pair.target)];
    if (normals != nullptr) n.col(i) = (*normals)[static_cast<std::size_t>(pair.target)];
  }
  if (normals == nullptr) return AbsoluteOrientation(p, q, w).transform;
  // Horn steps on the fixed pairs, the feet recomputed after each: their fixed point is the
  // point-to-plane optimum of these pairs.
  Eigen::Isometry3d total = Eigen::Isometry3d::Identity();
  const double rotation_tolerance = options.rotation_tolerance_degrees * std::numbers::pi / 180;
  Eigen::Matrix3Xd feet(3, count);
  for (int step = 0; step < options.projection_steps; ++step) {
    for (Eigen::Index i = 0; i < count; ++i) feet.col(i) = p.col(i) + (q.col(i) - p.col(i)).dot(n.col(i)) * n.col(i);
    const Eigen::Isometry3d update = AbsoluteOrientation(p, feet, w).transform;
    p = (update.linear() * p).colwise() + update.translation();
    total = update * total;
    if (Eigen::AngleAxisd(update.linear()).angle() <= rotation_tolerance &&
        update.translation().norm() <= options.translation_tolerance_mm) {
      break;
    }
  }
  return total;
}

// Linearised point-to-plane step: R ~ I + [w]x, minimise sum ((p + w x p + t - q) . n)^2 over (w, t).
Eigen::Isometry3d PointToPlaneUpdate(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& moved,
                                     const PointKdTree& target, const std::vector<Eigen::Vector3d>& normals,
                                     const std::vector<Pair>& pairs, bool depth_weighting) {
  // Centre the points for conditioning: rotate about their centroid.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Pair& pair : pairs) centre += moved[static_cast<std::size_t>(pair.source)];
  centre /= static_cast<double>(pairs.size());
  Eigen::Matrix<double, 6, 6> normal_matrix = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
  for (const Pair& pair : pairs) {
    const Eigen::Vector3d p = moved[static_cast<std::size_t>(pair.source)] - centre;
    const Eigen::Vector3d q = target.points()[static_cast<std::size_t>(pair.target)] - centre;
    const Eigen::Vector3d& n = normals[static_cast<std::size_t>(pair.target)];
    Eigen::Matrix<double, 6, 1> row;
    row << p.cross(n), n;
    const double w = PairWeight(source, target, pair, depth_weighting);
    normal_matrix += w * row * row.transpose();
    rhs -= w * row * (p - q).dot(n);
  }
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solver(normal_matrix);
  CheckInput(solver.info() == Eigen::Success && solver.isPositive(), "AlignPointClouds",
             "the point-to-plane system is singular (the paired surfaces do not constrain the pose)");
  const Eigen::Matrix<double, 6, 1> x = solver.solve(rhs);
  CheckInput(x.allFinite(), "AlignPointClouds", "the point-to-plane system is singular");
  const Eigen::Vector3d w = x.head<3>();
  Eigen::Isometry3d about_centre = Eigen::Isometry3d::Identity();
  if (w.norm() > 0) about_centre.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  about_centre.translation() = x.tail<3>();
  return Eigen::Translation3d(centre) * about_centre * Eigen::Translation3d(-centre);
}

}  // namespace

void IcpOptions::Check() const {
  constexpr const char* kContext = "IcpOptions";
  CheckInput(max_iterations >= 1, kContext, "max_iterations must be at least 1");
  CheckInput(std::isfinite(final_max_distance_mm) && final_max_distance_mm > 0, kContext,
             "final_max_distance_mm must be positive");
  CheckInput(std::isfinite(initial_max_distance_mm) && initial_max_distance_mm >= final_max_distance_mm, kContext,
             "initial_max_distance_mm must be at least final_max_distance_mm");
  CheckInput(distance_shrink > 0 && distance_shrink <= 1, kContext, "distance_shrink must lie in (0, 1]");
  CheckInput(trim_fraction > 0 && trim_fraction <= 1, kContext, "trim_fraction must lie in (0, 1]");
  CheckInput(min_pairs >= 3, kContext, "min_pairs must be at least 3");
  CheckInput(std::isfinite(rotation_tolerance_degrees) && rotation_tolerance_degrees >= 0, kContext,
             "rotation_tolerance_degrees must be non-negative");
  CheckInput(std::isfinite(translation_tolerance_mm) && translation_tolerance_mm >= 0, kContext,
             "translation_tolerance_mm must be non-negative");
  CheckInput(num_threads >= 0, kContext, "num_threads must be non-negative");
  CheckInput(projection_steps >= 1, kContext, "projection_steps must be at least 1");
}

IcpResult AlignPointClouds(const std::vector<Eigen::Vector3d>& source, const PointKdTree& target,
                           const std::vector<Eigen::Vector3d>& target_normals, const Eigen::Isometry3d& initial,
                           const IcpOptions& options) {
  options.Check();
  constexpr const char* kContext = "AlignPointClouds";
  CheckInput(!source.empty(), kContext, "the source cloud is empty");
  CheckInput(target.size() > 0, kContext, "the target cloud is empty");
  CheckInput(options.method == IcpMethod::kPointToPoint || static_cast<std::int64_t>(target_normals.size()) == target.size(),
             kContext, "this ICP method needs one normal a target point");
  CheckInput(initial.matrix().allFinite(), kContext, "the initial transform is not finite");

  IcpResult result;
  result.source_to_target = initial;
  std::vector<Eigen::Vector3d> moved(source.size());
  const auto move_source = [&] {
    ParallelFor(
        0, static_cast<std::int64_t>(source.size()),
        [&](std::int64_t begin, std::int64_t end) {
          for (std::int64_t i = begin; i < end; ++i) {
            moved[static_cast<std::size_t>(i)] = result.source_to_target * source[static_cast<std::size_t>(i)];
          }
        },
        ParallelOptions{options.num_threads, 1024});
  };
  const auto check_pairs = [&](const std::vector<Pair>& pairs, double distance) {
    CheckInput(static_cast<int>(pairs.size()) >= options.min_pairs, kContext,
               "only " + std::to_string(pairs.size()) + " point pairs within " + std::to_string(distance) +
                   " mm (at least " + std::to_string(options.min_pairs) +
                   " needed): the views do not overlap or the initial guess is too far off");
  };

  const double rotation_tolerance = options.rotation_tolerance_degrees * std::numbers::pi / 180;
  double distance = options.initial_max_distance_mm;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    move_source();
    std::int64_t within = 0;
    const std::vector<Pair> pairs =
        MatchAndTrim(moved, target, distance, options.trim_fraction, options.num_threads, &within);
    check_pairs(pairs, distance);
    result.statistics.rms_history_mm.push_back(RmsOf(pairs));
    Eigen::Isometry3d update;
    switch (options.method) {
      case IcpMethod::kPointToPoint:
        update = HornUpdate(source, moved, target, nullptr, pairs, options);
        break;
      case IcpMethod::kProjectedPoint:
        update = HornUpdate(source, moved, target, &target_normals, pairs, options);
        break;
      case IcpMethod::kPointToPlane:
        update = PointToPlaneUpdate(source, moved, target, target_normals, pairs, options.depth_weighting);
        break;
    }
    result.source_to_target = update * result.source_to_target;
    result.source_to_target.linear() = Eigen::Quaterniond(result.source_to_target.rotation()).normalized().toRotationMatrix();
    ++result.statistics.iterations;
    const bool at_final_distance = distance <= options.final_max_distance_mm;
    const double angle = Eigen::AngleAxisd(update.linear()).angle();
    if (at_final_distance && angle <= rotation_tolerance &&
        update.translation().norm() <= options.translation_tolerance_mm) {
      result.statistics.converged = true;
      break;
    }
    distance = std::max(options.final_max_distance_mm, distance * options.distance_shrink);
  }

  move_source();
  std::int64_t within = 0;
  const std::vector<Pair> pairs = MatchAndTrim(moved, target, options.final_max_distance_mm, options.trim_fraction,
                                               options.num_threads, &within);
  check_pairs(pairs, options.final_max_distance_mm);
  result.statistics.rms_mm = RmsOf(pairs);
  result.statistics.pairs = static_cast<std::int64_t>(pairs.size());
  result.statistics.inlier_fraction = static_cast<double>(within) / static_cast<double>(source.size());
  return result;
}

}  // namespace handpose
