#include "handpose/synth/scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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

// The ray's distance to a capsule's axis, from dense samples along the segment.
double RayDistanceToAxis(const Capsule& capsule, const Eigen::Vector3d& ray) {
  double distance = 1e9;
  for (int k = 0; k <= 2000; ++k) {
    const Eigen::Vector3d point = capsule.a + (capsule.b - capsule.a) * (k / 2000.0);
    distance = std::min(distance, (point - point.dot(ray) * ray).norm());
  }
  return distance;
}

// Rays are culled against a sphere around each capsule; none near the silhouette may be lost. Every
// ray that passes clearly inside a capsule hits it, every ray clearly outside sees the wall. The
// short capsule fills its bounding sphere, so a cull too tight shows at its whole rim.
TEST(RaycastScene, EveryRayThroughACapsuleHitsIt) {
  Scene scene;
  scene.planes.push_back({Eigen::Vector3d(0, 0, -1), -2000});
  scene.capsules.push_back({Eigen::Vector3d(-150, -80, 700), Eigen::Vector3d(80, 60, 950), 40});
  scene.capsules.push_back({Eigen::Vector3d(250, 150, 900), Eigen::Vector3d(252, 150, 900), 60});
  const CameraIntrinsics camera = SmallCamera();
  const cv::Mat depth = RaycastScene(scene, camera, Eigen::Isometry3d::Identity());
  int inside = 0, outside = 0;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray = Eigen::Vector3d((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1).normalized();
      bool clearly_inside = false, clearly_outside = true;
      for (const Capsule& capsule : scene.capsules) {
        const double distance = RayDistanceToAxis(capsule, ray);
        clearly_inside = clearly_inside || distance < capsule.radius - 0.5;
        clearly_outside = clearly_outside && distance > capsule.radius + 0.5;
      }
      if (clearly_inside) {
        ++inside;
        EXPECT_LT(depth.at<float>(v, u), 1500) << "pixel " << u << ", " << v;
      } else if (clearly_outside) {
        ++outside;
        EXPECT_NEAR(depth.at<float>(v, u), 2000, 1e-3) << "pixel " << u << ", " << v;
      }
    }
  }
  EXPECT_GT(inside, 500);
  EXPECT_GT(outside, 5000);
}

// Boxes are culled against their bounding sphere too, which is tightest at the corners: a ray to a
// point just inside each corner of a turned box must stop at or before that point.
TEST(RaycastScene, RaysToATurnedBoxsCornersHitIt) {
  Scene scene;
  scene.planes.push_back({Eigen::Vector3d(0, 0, -1), -3000});
  Box box;
  box.world_from_box = Eigen::Translation3d(50, -30, 1200) * Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX());
  box.half_size = Eigen::Vector3d(200, 120, 160);
  scene.boxes.push_back(box);
  const CameraIntrinsics camera = SmallCamera();
  const cv::Mat depth = RaycastScene(scene, camera, Eigen::Isometry3d::Identity());
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d sign((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
    const Eigen::Vector3d point = box.world_from_box * (0.8 * sign.cwiseProduct(box.half_size));
    const Eigen::Vector3d uvd = XyzToUvd(camera, point);
    const int u = static_cast<int>(std::lround(uvd.x())), v = static_cast<int>(std::lround(uvd.y()));
    ASSERT_TRUE(u >= 0 && u < camera.width && v >= 0 && v < camera.height) << "corner " << corner;
    EXPECT_LT(depth.at<float>(v, u), uvd.z() + 15) << "corner " << corner << " (the wall is at 3000 mm)";
  }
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
