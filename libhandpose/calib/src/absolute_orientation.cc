#include "handpose/calib/absolute_orientation.h"

#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "handpose/core/error.h"

namespace handpose {

void AbsoluteOrientationOptions::Check() const {
  CheckInput(std::isfinite(min_eigenvalue_gap) && min_eigenvalue_gap >= 0 && min_eigenvalue_gap < 1,
             "AbsoluteOrientationOptions", "min_eigenvalue_gap must lie in [0, 1)");
}

AbsoluteOrientationResult AbsoluteOrientation(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target,
                                              const Eigen::VectorXd& weights,
                                              const AbsoluteOrientationOptions& options) {
  options.Check();
  constexpr const char* kContext = "AbsoluteOrientation";
  const Eigen::Index n = source.cols();
  CheckInput(target.cols() == n, kContext,
             "source and target differ in size (" + std::to_string(n) + " and " + std::to_string(target.cols()) +
                 " points)");
  CheckInput(weights.size() == 0 || weights.size() == n, kContext,
             "there must be one weight a correspondence (" + std::to_string(weights.size()) + " for " +
                 std::to_string(n) + ")");
  CheckInput(n >= 3, kContext, "needs at least 3 correspondences, got " + std::to_string(n));
  CheckInput(source.allFinite() && target.allFinite(), kContext, "a point coordinate is not finite");
  const Eigen::VectorXd w = weights.size() == 0 ? Eigen::VectorXd::Ones(n) : weights;
  CheckInput(w.allFinite() && w.minCoeff() >= 0, kContext, "weights must be finite and non-negative");
  const double total = w.sum();
  CheckInput(total > 0, kContext, "the weights sum to zero");

  const Eigen::Vector3d source_mean = source * w / total;
  const Eigen::Vector3d target_mean = target * w / total;
  const Eigen::Matrix3Xd p = source.colwise() - source_mean;
  const Eigen::Matrix3Xd q = target.colwise() - target_mean;
  // M = sum w p' q'^T; S(a, b) = sum w p'_a q'_b.
  const Eigen::Matrix3d s = p * w.asDiagonal() * q.transpose();
  const double source_spread = (p.colwise().squaredNorm().transpose().array() * w.array()).sum();
  const double target_spread = (q.colwise().squaredNorm().transpose().array() * w.array()).sum();

  Eigen::Matrix4d horn;
  horn << s(0, 0) + s(1, 1) + s(2, 2), s(1, 2) - s(2, 1), s(2, 0) - s(0, 2), s(0, 1) - s(1, 0),  //
      s(1, 2) - s(2, 1), s(0, 0) - s(1, 1) - s(2, 2), s(0, 1) + s(1, 0), s(2, 0) + s(0, 2),        //
      s(2, 0) - s(0, 2), s(0, 1) + s(1, 0), -s(0, 0) + s(1, 1) - s(2, 2), s(1, 2) + s(2, 1),       //
      s(0, 1) - s(1, 0), s(2, 0) + s(0, 2), s(1, 2) + s(2, 1), -s(0, 0) - s(1, 1) + s(2, 2);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(horn);
  CheckInput(eigen.info() == Eigen::Success, kContext, "the eigen-decomposition failed");
  const Eigen::Vector4d values = eigen.eigenvalues();  // ascending
  const double eigen_scale = source_spread + target_spread;
  CheckInput(eigen_scale > 0 && values(3) - values(2) > options.min_eigenvalue_gap * eigen_scale, kContext,
             "the rotation is not determined: the points coincide or lie on one line");

  const Eigen::Vector4d v = eigen.eigenvectors().col(3);
  const Eigen::Quaterniond rotation = Eigen::Quaterniond(v(0), v(1), v(2), v(3)).normalized();
  AbsoluteOrientationResult result;
  if (options.estimate_scale) {
    CheckInput(source_spread > 0, kContext, "the scale is not determined: the source points coincide");
    result.scale = values(3) / source_spread;
  }
  result.transform.linear() = rotation.toRotationMatrix();
  result.transform.translation() = target_mean - result.scale * (result.transform.linear() * source_mean);
  const Eigen::Matrix3Xd residual =
      ((result.scale * result.transform.linear()) * source).colwise() + result.transform.translation() - target;
  result.rms = std::sqrt((residual.colwise().squaredNorm().transpose().array() * w.array()).sum() / total);
  return result;
}

}  // namespace handpose
