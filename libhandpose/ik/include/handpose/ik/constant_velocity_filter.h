// A constant-velocity Kalman filter on a vector of values (the paper's future work: temporal
// coherence). Every coordinate is an independent track with state (value, velocity) per frame,
//   x_{t+1} = x_t + v_t,  v_{t+1} = v_t + a_t,   a_t ~ N(0, q^2)   (q = process_noise),
//   z_t = x_t + n_t,      n_t ~ N(0, r^2)                           (r = measurement_noise),
// with the discrete white-noise-acceleration covariance Q = q^2 [1/4 1/2; 1/2 1]. All coordinates share
// the same model, so they share one 2 x 2 covariance. The ratio q / r trades jitter for lag: a small
// q smooths more and follows accelerations later. Used on the IK's coefficients or keypoints;
// docs/results.md, "Inverse kinematics", measures jitter and lag on a synthetic track.
#pragma once

#include <Eigen/Core>

namespace handpose {

struct ConstantVelocityFilterOptions {
  // q: standard deviation of the acceleration per frame^2, in the measurements' unit. > 0.
  double process_noise = 0.5;
  // r: standard deviation of a measurement. > 0.
  double measurement_noise = 2.0;

  void Check() const;
};

class ConstantVelocityFilter {
 public:
  ConstantVelocityFilter(int dimension, const ConstantVelocityFilterOptions& options = {});

  int dimension() const { return static_cast<int>(position_.size()); }
  // Forgets the track; the next Update starts it again at its measurement.
  void Reset();
  // Predicts one frame ahead and corrects with the measurement; writes the filtered values into
  // filtered (dimension() entries, may alias measurement). Allocates nothing.
  void Update(const Eigen::Ref<const Eigen::VectorXd>& measurement, Eigen::Ref<Eigen::VectorXd> filtered);

 private:
  ConstantVelocityFilterOptions options_;
  Eigen::VectorXd position_;
  Eigen::VectorXd velocity_;
  Eigen::Matrix2d covariance_ = Eigen::Matrix2d::Zero();
  bool started_ = false;
};

}  // namespace handpose
