// Absolute orientation: the rigid transform (and optionally a scale) that best maps one set of 3D
// points onto corresponding points, in closed form.
//
// Given weighted correspondences (p_i, q_i, w_i >= 0) this returns R, t (and s) minimising
//   sum_i w_i |s R p_i + t - q_i|^2
// with Horn's unit-quaternion method (B. K. P. Horn, "Closed-form solution of absolute orientation
// using unit quaternions", JOSA A 4(4), 1987): with the weighted centroids removed, p'_i and q'_i, the
// cross-covariance M = sum_i w_i p'_i q'_i^T gives a symmetric 4x4 matrix N whose eigenvector of the
// largest eigenvalue is the optimal rotation as a unit quaternion; the translation maps the centroid of
// p onto that of q. Camera calibration uses it for every rigid update of its point-to-point ICP, as the
// paper's calibration did. With estimate_scale, s = sum w q'.(R p') / sum w |p'|^2, the least-squares
// scale of the objective above (Horn's section 2.C; not his symmetric variant, which minimises a
// different objective).
//
// Degenerate input is an Error rather than an arbitrary answer: fewer than 3 correspondences, sizes
// that differ, non-finite coordinates or weights, negative weights or a zero total weight, and point
// sets whose rotation is not determined (all points coincident or on one line, in either set: the top
// eigenvalue of N is then not simple).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace handpose {

struct AbsoluteOrientationOptions {
  // Also estimate a uniform scale s (off: s = 1, a rigid transform).
  bool estimate_scale = false;
  // The rotation counts as undetermined when the gap between the two largest eigenvalues of N is
  // below this fraction of sum w (|p'|^2 + |q'|^2) (the scale of N's eigenvalues).
  double min_eigenvalue_gap = 1e-10;

  // Throws Error unless min_eigenvalue_gap is finite and in [0, 1).
  void Check() const;
};

struct AbsoluteOrientationResult {
  // Maps the source points onto the targets: q ~ scale * rotation * p + translation. The Isometry
  // holds the rotation and translation; the scale (1 unless estimated) is separate.
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  double scale = 1;
  // sqrt(sum w_i |s R p_i + t - q_i|^2 / sum w_i): the weighted residual (same units as the points).
  double rms = 0;
};

// source and target: 3 x n, column i of each a correspondence. weights: n non-negative values, or
// empty for all 1.
AbsoluteOrientationResult AbsoluteOrientation(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target,
                                              const Eigen::VectorXd& weights = Eigen::VectorXd(),
                                              const AbsoluteOrientationOptions& options = {});

}  // namespace handpose
