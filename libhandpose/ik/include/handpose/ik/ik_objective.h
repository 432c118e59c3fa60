// The IK objective of the paper (Eq. 4) with the soft bound term Phi(C):
//   f(C) = sum_i c_i |r_i(C)|^2 + lambda Phi(C),
// where, for target i of confidence c_i at (u_i, v_i, d_i) and the model keypoint projected to
// (u, v, d) = project(x_k(C, s)) through the camera,
//   r_i = (u - u_i, v - v_i, w_d rho(d - d_i))   for a 3D target (a depth was found),
//   r_i = (u - u_i, v - v_i, 0)                 for a 2D target,
// with rho(x) = x (the paper's L2) unless occlusion_tolerance_mm tau > 0; then a keypoint further
// from the camera than its target, which may be hidden behind something nearer (a finger in front of
// another), pays a residual that saturates, rho(x) = tau x / sqrt(tau^2 + x^2) for x > 0, while one in
// front of the surface seen there, which cannot be, keeps rho(x) = x (both meet with slope 1 at 0)
// unless front_tolerance_mm > 0: a depth looked up a few pixels beside a thin finger may be that of
// whatever lies behind it, so the side in front may saturate too, at its own tolerance. The image
// part (u - u_i, v - v_i) may saturate the same way in its length (image_tolerance_px).
// The tracker uses it for depth looked up in the image (make_ik_targets.h); 3D labels keep the L2.
// Image differences are in pixels, depth differences in mm times depth_weight (1 px ~ 1 mm at 590 mm
// from the NYU camera). The paper sums distances |r_i|; handpose sums their squares, so that the local
// solver (Ceres Levenberg-Marquardt, ik_levenberg_marquardt.h) minimises the same function as the
// swarm, and the comparison between them is fair. Phi(C) (pose_coefficients.h) is zero inside the
// coefficient bounds and linear outside; the swarm searches slightly beyond the bounds so that it is a
// soft term there, and LM holds the angles inside them (where Phi is zero).
//
// The residuals are a template on the scalar, so Ceres differentiates the very code the swarm calls.
// A keypoint behind or at the camera (z < min_depth_mm) gets a large constant residual instead of a
// projection.
//
// An articulation prior (beyond the paper; off unless articulation_prior_weight > 0 and a prior is
// set): the tracker sets the previous frame's pose, and each joint angle j pays
// w (C_j - P_j)^2, one more residual an angle after the targets' (ResidualCount). A finger the heat
// maps lose for a frame (the thumb hidden behind the palm) then stays near where it was rather than
// jumping between its bounds.
#pragma once

#include <vector>

#include "handpose/core/camera.h"
#include "handpose/ik/ik_target.h"
#include "handpose/model/hand_model.h"

namespace handpose {

struct IkObjectiveOptions {
  // w_d: weight of a depth difference (per mm) relative to an image difference (per px). >= 0.
  double depth_weight = 1.0;
  // lambda: weight of Phi(C). >= 0.
  double bound_weight = 1.0;
  // Keypoints nearer than this (mm) are treated as invalid (behind the camera). > 0.
  double min_depth_mm = 50;
  // tau of rho above (mm): how far behind its target a keypoint may lie before the depth stops
  // pulling it forward; 0 for the symmetric L2. >= 0.
  double occlusion_tolerance_mm = 0;
  // The same for a keypoint in front of its target (mm); 0 keeps the L2 on that side. >= 0.
  double front_tolerance_mm = 0;
  // tau of the image residual (px): its length l becomes tau l / sqrt(tau^2 + l^2), so that a target
  // far off (a keypoint the network put on the wrong finger) pulls with a bounded force; 0 keeps the
  // L2. >= 0.
  double image_tolerance_px = 0;
  // w of the articulation prior: a joint angle's squared difference (rad^2) from the prior's weighs
  // as much as w squared image residuals (px^2). 0: none. >= 0.
  double articulation_prior_weight = 0;

  void Check() const;
};

class IkObjective {
 public:
  // The residual each component gets for a keypoint nearer than min_depth_mm.
  static constexpr double kInvalidResidual = 1e4;

  IkObjective(const HandModel& model, const CameraIntrinsics& camera, const IkObjectiveOptions& options = {});

  const HandModel& model() const { return *model_; }
  const CameraIntrinsics& camera() const { return camera_; }
  const IkObjectiveOptions& options() const { return options_; }

  // The articulation prior's pose (its angles are used), until cleared; it acts only while
  // options().articulation_prior_weight > 0.
  void SetArticulationPrior(const PoseCoefficients& prior);
  void ClearArticulationPrior() { has_prior_ = false; }
  bool prior_active() const { return has_prior_ && options_.articulation_prior_weight > 0; }

  // Residuals for this many targets: 3 a target, and one a joint angle while the prior acts.
  int ResidualCount(std::size_t targets) const {
    return static_cast<int>(3 * targets) + (prior_active() ? kPriorResidualCount : 0);
  }
  static constexpr int kPriorResidualCount = kPoseCoefficientCount - coeff::kWristTheta;

  // 3 residuals a target (the third 0 for 2D targets), weighted by sqrt(confidence), then the prior's
  // (ResidualCount(targets.size()) values in all). joints is a reused buffer.
  template <typename T>
  void Residuals(const T* coefficients, const T& scale, const std::vector<IkTarget>& targets,
                 std::vector<RigidTransform<T>>& joints, T* residuals) const;

  // f(C) for 42 coefficients; joints is a reused buffer (no allocation once sized).
  double Value(const PoseCoefficients& coefficients, double scale, const std::vector<IkTarget>& targets,
               std::vector<RigidTransform<double>>& joints) const;
  double Value(const PoseCoefficients& coefficients, double scale, const std::vector<IkTarget>& targets) const;

 private:
  const HandModel* model_;
  CameraIntrinsics camera_;
  IkObjectiveOptions options_;
  bool has_prior_ = false;
  PoseCoefficients prior_ = PoseCoefficients::Zero();
};

template <typename T>
void IkObjective::Residuals(const T* coefficients, const T& scale, const std::vector<IkTarget>& targets,
                            std::vector<RigidTransform<T>>& joints, T* residuals) const {
  using std::sqrt;
  model_->rig().Pose(coefficients, scale, joints);
  const std::vector<Keypoint>& keypoints = model_->keypoints();
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const IkTarget& target = targets[i];
    const Keypoint& keypoint = keypoints[static_cast<std::size_t>(target.keypoint)];
    const Eigen::Matrix<T, 3, 1> p = joints[static_cast<std::size_t>(keypoint.joint)] * keypoint.local.cast<T>();
    T* r = residuals + 3 * i;
    if (!(p.z() > T(options_.min_depth_mm))) {
      r[0] = r[1] = r[2] = T(kInvalidResidual);
      continue;
    }
    const double weight = std::sqrt(target.confidence);
    const T u = T(camera_.fx) * p.x() / p.z() + T(camera_.cx);
    const T v = T(camera_.fy) * p.y() / p.z() + T(camera_.cy);
    T du = u - T(target.uvd.x()), dv = v - T(target.uvd.y());
    if (options_.image_tolerance_px > 0) {  // |(du, dv)| -> tau |(du, dv)| / sqrt(tau^2 + |(du, dv)|^2)
      const double tau = options_.image_tolerance_px;
      const T shrink = T(tau) / sqrt(T(tau * tau) + du * du + dv * dv);
      du *= shrink;
      dv *= shrink;
    }
    r[0] = T(weight) * du;
    r[1] = T(weight) * dv;
    if (!target.has_depth) {
      r[2] = T(0);
      continue;
    }
    const T behind = p.z() - T(target.uvd.z());
    const double tau = behind > T(0) ? options_.occlusion_tolerance_mm : options_.front_tolerance_mm;
    const T rho = tau > 0 ? T(tau) * behind / sqrt(T(tau * tau) + behind * behind) : behind;
    r[2] = T(weight * options_.depth_weight) * rho;
  }
  if (!prior_active()) return;
  const double prior_scale = std::sqrt(options_.articulation_prior_weight);
  T* r = residuals + 3 * targets.size();
  for (int c = coeff::kWristTheta; c < kPoseCoefficientCount; ++c) {
    *r++ = T(prior_scale) * (coefficients[c] - T(prior_[c]));
  }
}

}  // namespace handpose
