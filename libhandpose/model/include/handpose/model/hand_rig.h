// HandRig: how the 42 pose coefficients drive a LibHand-style skeleton. Forward kinematics is a
// template on the scalar type, so the same code poses the hand for rendering (double) and for
// automatic differentiation in solvers (ceres::Jet).
//
// The hand's frame: a point q of the model (mm, the file's scene frame) lands in the camera frame at
//   x = p + R(omega) B s q,
// p = (HAND_POS_X, _Y, _Z) in mm, omega = (HAND_ORIENT_X, _Y, _Z) a rotation vector, s the per-user
// scale (1 = the model's size) and B the fixed base that makes omega = 0 the rest posture of the NYU
// fitting code: palm towards the camera, fingers up (-y). The origin of q is mid-palm, between the
// wrist and the knuckles. A rotation vector moves smoothly in every direction for |omega| < pi, which
// Euler angles do not near their singularities: that is what a swarm needs.
//
// A left hand is the right hand's mirror image: its base is M B with M = diag(-1, 1, 1), the mirror
// of the camera's x axis, and nothing else changes. So the left hand posed by C is exactly the mirror
// image, through the camera's x = 0 plane, of the right hand posed by MirrorPoseCoefficients(C)
// (mirror_pose_coefficients.h), and a mesh whose triangles wind outwards for the right hand winds
// inwards once posed as a left one (the renderer culls accordingly).
//
// Below the root every driven joint's local transform is its rest transform times rotations about its
// own axes (Blender bones: y along the bone, x flexion, z spread), in the NYU fitting code's order:
//   carpals              Rx(WRIST_PHI) Rz(WRIST_THETA)
//   finger5joint1        Ry(THUMB_TWIST) Rz(THUMB_THETA) Rx(THUMB_PHI)
//   finger5joint2        Rz(THUMB_K1_THETA) Rx(THUMB_K1_PHI)
//   finger5joint3        Rx(THUMB_K2_PHI)
//   Bone, Bone.001..003  Rz(Fi_ROOT_THETA) Rx(Fi_ROOT_PHI)                 (finger roots, i = 0..3)
//   finger{i+1}joint1    Ry(Fi_TWIST) Rz(Fi_THETA) Rx(Fi_PHI)
//   finger{i+1}joint2    Rx(Fi_KNUCKLE_MID)
//   finger{i+1}joint3    Rx(Fi_KNUCKLE_END)
// Negative phi and knuckle angles flex the finger towards the palm. All-zero angles give the model's
// rest (bind) pose.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "handpose/model/hand_side.h"
#include "handpose/model/pose_coefficients.h"
#include "handpose/model/skeleton.h"

namespace handpose {

template <typename T>
struct RigidTransform {
  Eigen::Matrix<T, 3, 3> linear;  // rotation (or, in mirrored rest frames, an orthogonal matrix)
  Eigen::Matrix<T, 3, 1> translation;

  Eigen::Matrix<T, 3, 1> operator*(const Eigen::Matrix<T, 3, 1>& point) const { return linear * point + translation; }
  RigidTransform operator*(const RigidTransform& other) const {
    return {linear * other.linear, linear * other.translation + translation};
  }
};

enum class Axis { kX, kY, kZ };

// One rotation of a joint's local transform: about `axis` by coefficient `coefficient`.
struct JointRotation {
  Axis axis;
  int coefficient;
};

class HandRig {
 public:
  // Builds the rig for a skeleton with LibHand's joint names (finger{1..5}joint{1..3}, carpals,
  // metacarpals, Bone, Bone.001..003; assimp may spell the dots as underscores). Throws Error naming
  // the first missing joint.
  explicit HandRig(const Skeleton& skeleton, HandSide side = HandSide::kRight);

  const Skeleton& skeleton() const { return skeleton_; }
  HandSide side() const { return side_; }
  // The rotations applied to joint j, in order (empty for undriven joints).
  const std::vector<JointRotation>& rotations(int joint) const { return rotations_[static_cast<std::size_t>(joint)]; }
  // Joints whose transform a coefficient changes directly.
  int DrivenJoint(int coefficient) const;

  // The fixed base B of the hand's frame (see above): the right hand's, or the left hand's M B.
  static Eigen::Matrix3d Base(HandSide side = HandSide::kRight);

  // Camera-from-joint transforms of every joint for the coefficients (kPoseCoefficientCount values)
  // and the per-user scale. global is resized once and then reused.
  template <typename T>
  void Pose(const T* coefficients, const T& scale, std::vector<RigidTransform<T>>& global) const;

 private:
  Skeleton skeleton_;
  HandSide side_ = HandSide::kRight;
  Eigen::Matrix3d base_;
  std::vector<std::vector<JointRotation>> rotations_;
  std::vector<RigidTransform<double>> rest_;
};

// R = exp([omega]x), with a series expansion near zero that keeps derivatives exact.
template <typename T>
Eigen::Matrix<T, 3, 3> RotationVectorToMatrix(const Eigen::Matrix<T, 3, 1>& omega) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta_squared = omega.squaredNorm();
  Eigen::Matrix<T, 3, 3> cross;
  cross << T(0), -omega.z(), omega.y(), omega.z(), T(0), -omega.x(), -omega.y(), omega.x(), T(0);
  T a, b;  // R = I + a [w]x + b [w]x^2
  if (theta_squared > T(1e-12)) {
    const T theta = sqrt(theta_squared);
    a = sin(theta) / theta;
    b = (T(1) - cos(theta)) / theta_squared;
  } else {
    a = T(1) - theta_squared / T(6);
    b = T(0.5) - theta_squared / T(24);
  }
  return Eigen::Matrix<T, 3, 3>::Identity() + a * cross + b * cross * cross;
}

template <typename T>
Eigen::Matrix<T, 3, 3> AxisRotation(Axis axis, const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle);
  const T s = sin(angle);
  Eigen::Matrix<T, 3, 3> r = Eigen::Matrix<T, 3, 3>::Identity();
  switch (axis) {
    case Axis::kX: r << T(1), T(0), T(0), T(0), c, -s, T(0), s, c; break;
    case Axis::kY: r << c, T(0), s, T(0), T(1), T(0), -s, T(0), c; break;
    case Axis::kZ: r << c, -s, T(0), s, c, T(0), T(0), T(0), T(1); break;
  }
  return r;
}

template <typename T>
void HandRig::Pose(const T* coefficients, const T& scale, std::vector<RigidTransform<T>>& global) const {
  const Eigen::Matrix<T, 3, 1> position(coefficients[coeff::kPositionX], coefficients[coeff::kPositionY],
                                        coefficients[coeff::kPositionZ]);
  const Eigen::Matrix<T, 3, 1> omega(coefficients[coeff::kOrientationX], coefficients[coeff::kOrientationY],
                                     coefficients[coeff::kOrientationZ]);
  const RigidTransform<T> root{RotationVectorToMatrix(omega) * base_.cast<T>() * scale, position};
  global.resize(rest_.size());
  for (std::size_t j = 0; j < rest_.size(); ++j) {
    RigidTransform<T> local{rest_[j].linear.cast<T>(), rest_[j].translation.cast<T>()};
    for (const JointRotation& rotation : rotations_[j]) {
      local.linear = local.linear * AxisRotation(rotation.axis, coefficients[rotation.coefficient]);
    }
    const int parent = skeleton_.joint(static_cast<int>(j)).parent;
    global[j] = (parent < 0 ? root : global[static_cast<std::size_t>(parent)]) * local;
  }
}

}  // namespace handpose
