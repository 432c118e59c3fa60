#include "handpose/optim/box_bounds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "handpose/core/error.h"

namespace handpose {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(BoxBounds, ChecksItsShape) {
  BoxBounds bounds = BoxBounds::Uniform(3, -1, 1);
  EXPECT_NO_THROW(bounds.Check());
  EXPECT_EQ(bounds.Dimension(), 3);

  BoxBounds sizes = bounds;
  sizes.upper.resize(2);
  EXPECT_THROW(sizes.Check(), Error);

  BoxBounds order = bounds;
  order.lower[1] = 2;
  EXPECT_THROW(order.Check(), Error);

  BoxBounds nan = bounds;
  nan.upper[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(nan.Check(), Error);

  BoxBounds flags = bounds;
  flags.angular = {true, false};
  EXPECT_THROW(flags.Check(), Error);

  BoxBounds infinite_angle = bounds;
  infinite_angle.angular = {true, false, false};
  infinite_angle.upper[0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(infinite_angle.Check(), Error);

  EXPECT_THROW(BoxBounds().Check(), Error);
  EXPECT_THROW(bounds.CheckPoint(Eigen::VectorXd::Zero(2), "test"), Error);
  EXPECT_THROW(bounds.CheckPoint(Eigen::Vector3d(0, std::nan(""), 0), "test"), Error);
}

TEST(BoxBounds, ClipsOrdinaryCoordinates) {
  const BoxBounds bounds = BoxBounds::Uniform(2, -1, 2);
  Eigen::VectorXd x(2);
  x << -3, 5;
  EXPECT_FALSE(bounds.Contains(x));
  bounds.Project(x);
  EXPECT_EQ(x[0], -1);
  EXPECT_EQ(x[1], 2);
  EXPECT_TRUE(bounds.Contains(x));
  EXPECT_DOUBLE_EQ(bounds.Difference(0, 3.1, -3.1), 6.2);
}

TEST(BoxBounds, AngularCoordinatesWrapAndTakeTheShortWay) {
  BoxBounds bounds = BoxBounds::Uniform(2, -kPi, kPi);
  bounds.angular = {true, false};
  bounds.Check();
  // 3.1 - (-3.1) the short way is 6.2 - 2 pi.
  EXPECT_NEAR(bounds.Difference(0, 3.1, -3.1), 6.2 - 2 * kPi, 1e-12);
  EXPECT_NEAR(bounds.Difference(0, -3.1, 3.1), 2 * kPi - 6.2, 1e-12);
  EXPECT_NEAR(bounds.Difference(0, 0.5, 0.2), 0.3, 1e-12);
  // A whole turn: wrapped, not clipped.
  EXPECT_NEAR(bounds.Project(0, kPi + 0.5), -kPi + 0.5, 1e-12);
  EXPECT_NEAR(bounds.Project(0, -kPi - 0.5 - 4 * kPi), kPi - 0.5, 1e-12);
  EXPECT_EQ(bounds.Project(1, kPi + 0.5), kPi);
  // Narrower than a turn: clipped.
  BoxBounds narrow = BoxBounds::Uniform(1, -1, 1);
  narrow.angular = {true};
  EXPECT_EQ(narrow.Project(0, 1.5), 1);
  EXPECT_NEAR(narrow.Difference(0, 0.9, -0.9), 1.8, 1e-12);
}

}  // namespace
}  // namespace handpose
