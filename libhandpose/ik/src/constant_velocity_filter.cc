#include "handpose/ik/constant_velocity_filter.h"

#include <cmath>

#include "handpose/core/error.h"

namespace handpose {

void ConstantVelocityFilterOptions::Check() const {
  CheckInput(std::isfinite(process_noise) && process_noise > 0, "ConstantVelocityFilterOptions",
             "process_noise must be > 0");
  CheckInput(std::isfinite(measurement_noise) && measurement_noise > 0, "ConstantVelocityFilterOptions",
             "measurement_noise must be > 0");
}

ConstantVelocityFilter::ConstantVelocityFilter(int dimension, const ConstantVelocityFilterOptions& options)
    : options_(options) {
  options_.Check();
  CheckInput(dimension >= 1, "ConstantVelocityFilter", "dimension must be >= 1");
  position_ = Eigen::VectorXd::Zero(dimension);
  velocity_ = Eigen::VectorXd::Zero(dimension);
}

void ConstantVelocityFilter::Reset() { started_ = false; }

void ConstantVelocityFilter::Update(const Eigen::Ref<const Eigen::VectorXd>& measurement,
                                    Eigen::Ref<Eigen::VectorXd> filtered) {
  CheckInput(measurement.size() == position_.size() && filtered.size() == position_.size(),
             "ConstantVelocityFilter", "measurement of the wrong size");
  const double r2 = options_.measurement_noise * options_.measurement_noise;
  if (!started_) {
    position_ = measurement;
    velocity_.setZero();
    // Position known to the measurement noise; velocity unknown (a few measurement noises a frame).
    covariance_ << r2, 0, 0, 4 * r2;
    started_ = true;
    filtered = position_;
    return;
  }
  // Predict.
  position_ += velocity_;
  const double q2 = options_.process_noise * options_.process_noise;
  Eigen::Matrix2d f;
  f << 1, 1, 0, 1;
  Eigen::Matrix2d q;
  q << 0.25 * q2, 0.5 * q2, 0.5 * q2, q2;
  covariance_ = f * covariance_ * f.transpose() + q;
  // Correct (H = [1 0]).
  const double s = covariance_(0, 0) + r2;
  const double k0 = covariance_(0, 0) / s;
  const double k1 = covariance_(1, 0) / s;
  for (Eigen::Index i = 0; i < position_.size(); ++i) {
    const double innovation = measurement[i] - position_[i];
    position_[i] += k0 * innovation;
    velocity_[i] += k1 * innovation;
  }
  Eigen::Matrix2d updated;
  updated(0, 0) = (1 - k0) * covariance_(0, 0);
  updated(0, 1) = (1 - k0) * covariance_(0, 1);
  updated(1, 0) = covariance_(1, 0) - k1 * covariance_(0, 0);
  updated(1, 1) = covariance_(1, 1) - k1 * covariance_(0, 1);
  covariance_ = updated;
  filtered = position_;
}

}  // namespace handpose
