// Rigid alignment of two point clouds by ICP (iterative closest point, Besl & McKay 1992), the
// refinement step of camera calibration.
//
// Each iteration pairs every source point, moved by the current transform, with its nearest target
// point (a k-d tree), rejects pairs farther than a distance that shrinks from initial_max_distance_mm
// to final_max_distance_mm by distance_shrink an iteration (coarse at first, to pull in a rough
// guess; tight at the end, so that points outside the overlap of the two views and outliers do not
// bias the result), keeps the trim_fraction of the remaining pairs with the smallest distances
// (trimmed ICP, Chetverikov et al. 2002), and solves for the rigid update in closed form:
//  - kPointToPoint: minimise sum |R p + t - q|^2 with Horn's quaternion method
//    (absolute_orientation.h), the classic ICP. Between two depth views of one surface it is biased:
//    the views sample the surface at different points, so the nearest sample is not the surface point
//    the source point saw (worse with the terraces of disparity quantisation), and on large planes
//    (walls, floors) it slides slowly; on the tests' synthetic rooms it ends 0.1-0.7 degree and
//    2-85 mm off after 80 iterations (docs/results.md, "Camera calibration").
//  - kProjectedPoint (default): Horn steps on the pairs of the iteration with each target q replaced
//    by the foot of p on the target's tangent plane at q, p + ((q - p) . n) n, the feet recomputed
//    after each step (up to projection_steps): every rigid update is still a closed-form absolute
//    orientation, as in the paper's calibration, but the fixed point of these steps is the
//    point-to-plane optimum of the pairs (at it, sum w r_i n_i = 0 and sum w r_i p_i x n_i = 0, the
//    point-to-plane normal equations), so there is neither the sampling bias nor the slow sliding.
//    Needs target normals (estimate_normals.h).
//  - kPointToPlane: minimise sum ((R p + t - q) . n)^2 (Chen & Medioni 1992) linearised in the
//    rotation and solved as a 6x6 least-squares system; needs target normals.
// It stops when an update moves the transform by less than the tolerances once the distance has
// shrunk to its final value, or after max_iterations. Deterministic: the pairing runs in parallel but
// every sum is taken in index order.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "handpose/calib/point_kd_tree.h"

namespace handpose {

enum class IcpMethod { kPointToPoint, kProjectedPoint, kPointToPlane };

struct IcpOptions {
  // The pairing and update rule (above).
  IcpMethod method = IcpMethod::kProjectedPoint;
  // Iterations at most (>= 1).
  int max_iterations = 80;
  // Pairs farther apart than the current distance are rejected; the distance starts here (mm) ...
  double initial_max_distance_mm = 200;
  // ... shrinks by this factor an iteration (in (0, 1]) ...
  double distance_shrink = 0.85;
  // ... and stops shrinking here (mm, <= initial_max_distance_mm). It should exceed a few times the
  // depth noise of the two views.
  double final_max_distance_mm = 20;
  // Fraction of the pairs within the distance that are kept, the closest ones (in (0, 1]).
  double trim_fraction = 0.9;
  // Fewer kept pairs than this is an error (the views do not overlap, or the guess is far off).
  int min_pairs = 50;
  // Converged when an update rotates by less than this (degrees) and translates by less than
  // translation_tolerance_mm, with the distance at its final value.
  double rotation_tolerance_degrees = 1e-4;
  double translation_tolerance_mm = 1e-3;
  // Weigh each pair by 1 / (z_p^4 + z_q^4), the inverse of its summed depth variance (structured-light
  // noise and disparity quantisation grow with z^2; z in each point's own camera frame), instead of 1:
  // near, precise surfaces count more than a far, coarsely quantised wall.
  bool depth_weighting = true;
  // kProjectedPoint: Horn steps an iteration on its fixed pairs, the feet on the tangent planes
  // recomputed after each step (>= 1; stops early at the tolerances below).
  int projection_steps = 50;
  // Threads for the pairing (0 = all cores); the result does not depend on it.
  int num_threads = 0;

  // Throws Error naming the first field out of range.
  void Check() const;
};

struct IcpStatistics {
  // Iterations run (updates applied).
  int iterations = 0;
  // Whether the tolerances were met before max_iterations.
  bool converged = false;
  // Of the final transform, paired at final_max_distance_mm and trimmed as in the iterations: RMS
  // point-to-point distance of the kept pairs (mm), their number, and the fraction of the source
  // points within final_max_distance_mm of a target point.
  double rms_mm = 0;
  std::int64_t pairs = 0;
  double inlier_fraction = 0;
  // RMS of the kept pairs before each iteration's update (mm).
  std::vector<double> rms_history_mm;
};

struct IcpResult {
  // Maps source coordinates into the target's frame.
  Eigen::Isometry3d source_to_target = Eigen::Isometry3d::Identity();
  IcpStatistics statistics;
};

// source: points in their own frame; target: the indexed target cloud; target_normals: unit normals
// of the target's points (one a point) for kPointToPlane, ignored (may be empty) for kPointToPoint;
// initial: the starting source-to-target transform. Throws Error when the options are invalid, the
// source is empty, normals are missing, or fewer than min_pairs pairs survive an iteration.
IcpResult AlignPointClouds(const std::vector<Eigen::Vector3d>& source, const PointKdTree& target,
                           const std::vector<Eigen::Vector3d>& target_normals, const Eigen::Isometry3d& initial,
                           const IcpOptions& options = {});

}  // namespace handpose
