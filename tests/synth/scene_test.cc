#include "handpose/synth/scene.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "handpose/core/camera_presets.h"

namespace handpose {
namespace {

CameraIntrinsics SmallCamera() {
  CameraIntrinsics camera = NyuCameraIntrinsics();
  camera.width = 160;
  camera.height = 120;
  camera.fx /= 4;
  camera.fy /= 4;
  camera.cx = 80;
  camera.cy = 60;
  return camera;
}

TEST(RaycastScene, AWallGivesItsDistanceEverywhere) {
  Scene scene;
  scene.planes.push_back({Eigen::Vector3d(0, 0, -1), -1000});
  const cv::Mat depth = RaycastScene(scene, SmallCamera(), Eigen::Isometry3d::Identity());
  double low = 0, high = 0;
  cv::minMaxLoc(depth, &low, &high);
  EXPECT_NEAR(low, 1000, 1e-3);
  EXPECT_NEAR(high, 1000, 1e-3);
}

TEST(RaycastScene, CapsulesAndBoxesOccludeWhatIsBehind) {
  Scene scene;
  scene.planes.push_back({Eigen::Vector3d(0, 0, -1), -2000});
  scene.capsules.push_back({Eigen::Vector3d(0, -100, 800), Eigen::Vector3d(0, 100, 800), 50});
  Box box;
  box.world_from_box = Eigen::Translation3d(400, 0, 1500) * Eigen::Isometry3d::Identity();
  box.half_size = Eigen::Vector3d(100, 100, 100);
  scene.boxes.push_back(box);
  const CameraIntrinsics camera = SmallCamera();
  const cv::Mat depth = RaycastScene(scene, camera, Eigen::Isometry3d::Identity());
  EXPECT_NEAR(depth.at<float>(60, 80), 750, 0.5) << "the capsule's front at the image centre";
  const Eigen::Vector3d box_front = XyzToUvd(camera, Eigen::Vector3d(400, 0, 1400));
  EXPECT_NEAR(depth.at<float>(static_cast<int>(box_front.y()), static_cast<int>(box_front.x())), 1400, 0.5);
  EXPECT_NEAR(depth.at<float>(5, 5), 2000, 0.5);
  // Seen from a camera 100 mm to the right, everything shifts left.
  const Eigen::Isometry3d moved(Eigen::Translation3d(-100, 0, 0));
  const cv::Mat shifted = RaycastScene(scene, camera, moved);
  EXPECT_NEAR(shifted.at<float>(60, 80), 2000, 0.5) << "the capsule is no longer straight ahead";
}

TEST(RandomRoom, SameSeedSameRoom) {
  Rng a(3), b(3);
  const Scene first = RandomRoom({}, 1500, a), second = RandomRoom({}, 1500, b);
  ASSERT_EQ(first.boxes.size(), second.boxes.size());
  EXPECT_EQ(first.planes[0].offset, second.planes[0].offset);
  EXPECT_GE(-first.planes[0].offset, 1900) << "the wall stays behind the hand's working volume";
}

}  // namespace
}  // namespace handpose
