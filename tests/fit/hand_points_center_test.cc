#include "handpose/fit/hand_points_center.h"

#include <gtest/gtest.h>

#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

Camera NyuCamera(const Eigen::Isometry3d& camera_to_reference = Eigen::Isometry3d::Identity()) {
  Camera camera;
  camera.name = "nyu";
  camera.intrinsics = NyuCameraIntrinsics();
  camera.camera_to_reference = camera_to_reference;
  return camera;
}

TEST(HandPointsCenter, MedianOfTheMaskedReadingsInTheReferenceFrame) {
  const Camera camera = NyuCamera();
  cv::Mat depth(camera.intrinsics.height, camera.intrinsics.width, CV_16UC1, cv::Scalar(2000));
  cv::Mat mask(depth.size(), CV_8UC1, cv::Scalar(0));
  const cv::Rect hand(300, 220, 40, 40);  // centred on (319.5, 239.5)
  depth(hand).setTo(700);
  mask(hand).setTo(255);
  mask(cv::Rect(0, 0, 4, 4)).setTo(255);  // a few stray mask pixels on the background
  const auto center = HandPointsCenter({depth}, {mask}, {camera}, 1);
  ASSERT_TRUE(center.has_value());
  const Eigen::Vector3d expected = UvdToXyz(camera.intrinsics, {320, 240, 700});
  EXPECT_NEAR(center->x(), expected.x(), 2.5);  // the strays move the median by a pixel (1.2 mm)
  EXPECT_NEAR(center->y(), expected.y(), 2.5);
  EXPECT_DOUBLE_EQ(center->z(), 700) << "the median ignores the stray pixels";

  // Seen by a camera 100 mm to the side of the reference: the same point in the reference frame.
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.translation() = Eigen::Vector3d(100, 0, 0);
  const auto shifted = HandPointsCenter({depth}, {mask}, {NyuCamera(moved)}, 1);
  ASSERT_TRUE(shifted.has_value());
  EXPECT_NEAR(shifted->x(), center->x() + 100, 1e-9);

  // Too few hand readings, and bad inputs.
  const cv::Mat empty(depth.size(), CV_8UC1, cv::Scalar(0));
  EXPECT_FALSE(HandPointsCenter({depth}, {empty}, {camera}).has_value());
  EXPECT_THROW(HandPointsCenter({depth}, {}, {camera}), Error);
  EXPECT_THROW(HandPointsCenter({depth}, {cv::Mat(10, 10, CV_8UC1)}, {camera}), Error);
}

}  // namespace
}  // namespace handpose
