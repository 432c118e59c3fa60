#include "handpose/calib/absolute_orientation.h"

#include <gtest/gtest.h>

#include <numbers>

#include "handpose/core/error.h"
#include "handpose/core/random.h"

namespace handpose {
namespace {

Eigen::Matrix3Xd RandomPoints(int n, Rng& rng) {
  Eigen::Matrix3Xd points(3, n);
  for (int i = 0; i < n; ++i) points.col(i) << rng.Uniform(-300, 300), rng.Uniform(-300, 300), rng.Uniform(500, 1500);
  return points;
}

Eigen::Isometry3d KnownTransform() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -1, 0.2).normalized()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(120, -35, 480);
  return t;
}

double RotationErrorDegrees(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle() * 180 / std::numbers::pi;
}

TEST(AbsoluteOrientation, RecoversAKnownTransformExactly) {
  Rng rng(1);
  const Eigen::Matrix3Xd p = RandomPoints(20, rng);
  const Eigen::Isometry3d truth = KnownTransform();
  const Eigen::Matrix3Xd q = (truth.linear() * p).colwise() + truth.translation();
  const AbsoluteOrientationResult result = AbsoluteOrientation(p, q);
  EXPECT_LT((result.transform.linear() - truth.linear()).norm(), 1e-12);
  EXPECT_LT((result.transform.translation() - truth.translation()).norm(), 1e-9);
  EXPECT_EQ(result.scale, 1);
  EXPECT_LT(result.rms, 1e-9);
  EXPECT_NEAR(result.transform.linear().determinant(), 1, 1e-12);
}

TEST(AbsoluteOrientation, ThreePointsAndAPlaneAreEnough) {
  Eigen::Matrix3Xd p(3, 3);
  p << 0, 100, 0, 0, 0, 100, 1000, 1000, 1000;
  const Eigen::Isometry3d truth = KnownTransform();
  const Eigen::Matrix3Xd q = (truth.linear() * p).colwise() + truth.translation();
  const AbsoluteOrientationResult result = AbsoluteOrientation(p, q);
  EXPECT_LT((result.transform.matrix() - truth.matrix()).norm(), 1e-9);
}

TEST(AbsoluteOrientation, NoisyCorrespondencesWithinTolerance) {
  Rng rng(2);
  const int n = 2000;
  const double sigma = 2.0;  // mm
  const Eigen::Matrix3Xd p = RandomPoints(n, rng);
  const Eigen::Isometry3d truth = KnownTransform();
  Eigen::Matrix3Xd q = (truth.linear() * p).colwise() + truth.translation();
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d noise;
    noise << rng.Normal(), rng.Normal(), rng.Normal();
    q.col(i) += sigma * noise;
  }
  const AbsoluteOrientationResult result = AbsoluteOrientation(p, q);
  // Rotation error ~ sigma / (spread sqrt(n)) ~ 2 / (200 * 45) rad ~ 0.013 degrees; allow 4x.
  EXPECT_LT(RotationErrorDegrees(result.transform.linear(), truth.linear()), 0.05);
  // Translation: the centroid error sigma / sqrt(n) ~ 0.05 mm plus the rotation error times the
  // centroid's distance (1000 mm) ~ 0.2 mm.
  EXPECT_LT((result.transform.translation() - truth.translation()).norm(), 1.0);
  EXPECT_NEAR(result.rms, sigma * std::sqrt(3.0), 0.15);
}

TEST(AbsoluteOrientation, WeightsSelectTheirPoints) {
  Rng rng(3);
  const Eigen::Matrix3Xd p = RandomPoints(40, rng);
  const Eigen::Isometry3d truth = KnownTransform();
  Eigen::Matrix3Xd q = (truth.linear() * p).colwise() + truth.translation();
  Eigen::VectorXd w = Eigen::VectorXd::Ones(40);
  for (int i = 30; i < 40; ++i) {
    q.col(i) += Eigen::Vector3d(500, -200, 300);  // outliers ...
    w(i) = 0;                                     // ... weighted out
  }
  const AbsoluteOrientationResult result = AbsoluteOrientation(p, q, w);
  EXPECT_LT((result.transform.matrix() - truth.matrix()).norm(), 1e-9);
  EXPECT_LT(result.rms, 1e-9);
}

TEST(AbsoluteOrientation, EstimatesScaleWhenAsked) {
  Rng rng(4);
  const Eigen::Matrix3Xd p = RandomPoints(30, rng);
  const Eigen::Isometry3d truth = KnownTransform();
  const Eigen::Matrix3Xd q = ((1.25 * truth.linear()) * p).colwise() + truth.translation();
  AbsoluteOrientationOptions options;
  options.estimate_scale = true;
  const AbsoluteOrientationResult result = AbsoluteOrientation(p, q, Eigen::VectorXd(), options);
  EXPECT_NEAR(result.scale, 1.25, 1e-12);
  EXPECT_LT((result.transform.linear() - truth.linear()).norm(), 1e-12);
  EXPECT_LT((result.transform.translation() - truth.translation()).norm(), 1e-9);
  // Without it, the rigid fit leaves a residual.
  EXPECT_GT(AbsoluteOrientation(p, q).rms, 10);
}

void ExpectError(const Eigen::Matrix3Xd& p, const Eigen::Matrix3Xd& q, const Eigen::VectorXd& w, const std::string& what) {
  try {
    AbsoluteOrientation(p, q, w);
    ADD_FAILURE() << "no error; expected one containing '" << what << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("AbsoluteOrientation: ", 0), 0u) << e.what();
  }
}

TEST(AbsoluteOrientation, DegenerateInputIsAnError) {
  Rng rng(5);
  const Eigen::Matrix3Xd p = RandomPoints(10, rng);
  ExpectError(p.leftCols(2), p.leftCols(2), Eigen::VectorXd(), "at least 3");
  ExpectError(p, p.leftCols(9), Eigen::VectorXd(), "differ in size");
  ExpectError(p, p, Eigen::VectorXd::Ones(3), "one weight");
  ExpectError(p, p, Eigen::VectorXd::Zero(10), "sum to zero");
  Eigen::VectorXd negative = Eigen::VectorXd::Ones(10);
  negative(4) = -1;
  ExpectError(p, p, negative, "non-negative");
  Eigen::Matrix3Xd nan = p;
  nan(1, 3) = std::numeric_limits<double>::quiet_NaN();
  ExpectError(nan, p, Eigen::VectorXd(), "not finite");
  // Collinear points: the rotation about their line is free.
  Eigen::Matrix3Xd line(3, 10);
  for (int i = 0; i < 10; ++i) line.col(i) = Eigen::Vector3d(10, 20, 30) + i * Eigen::Vector3d(1, 2, -1);
  const Eigen::Isometry3d truth = KnownTransform();
  const Eigen::Matrix3Xd moved_line = (truth.linear() * line).colwise() + truth.translation();
  ExpectError(line, moved_line, Eigen::VectorXd(), "not determined");
  // Coincident points.
  const Eigen::Matrix3Xd same = Eigen::Vector3d(1, 2, 3).replicate(1, 10);
  ExpectError(same, same, Eigen::VectorXd(), "not determined");
  // Collinear targets only.
  ExpectError(p, (line.colwise() + Eigen::Vector3d(0, 0, 1)), Eigen::VectorXd(), "not determined");
  AbsoluteOrientationOptions bad;
  bad.min_eigenvalue_gap = -1;
  EXPECT_THROW(AbsoluteOrientation(p, p, Eigen::VectorXd(), bad), Error);
}

}  // namespace
}  // namespace handpose
