#include "synthetic_rig.h"

#include <numbers>

#include "handpose/core/random.h"
#include "handpose/synth/sensor_model.h"
#include "handpose/synth/synthesize_dataset.h"

namespace handpose::testing {

CameraIntrinsics ScaledNyuIntrinsics(int width, int height) {
  CameraIntrinsics k;
  const double sx = width / 640.0, sy = height / 480.0;
  k.fx = 588.03 * sx;
  k.fy = 587.07 * sy;
  k.cx = (320 + 0.5) * sx - 0.5;
  k.cy = (240 + 0.5) * sy - 0.5;
  k.width = width;
  k.height = height;
  return k;
}

Scene CalibrationScene(std::uint64_t seed) {
  Rng rng(seed);
  SceneOptions options;
  options.wall_min_mm = 1800;
  options.wall_max_mm = 2400;
  Scene scene = RandomRoom(options, 900, rng);
  const double floor = -scene.planes[1].offset;
  // A few boxes standing on the floor and one on a stand, around the pivot (0, 0, 700) and behind it.
  for (int i = 0; i < 4; ++i) {
    Box box;
    box.half_size << rng.Uniform(80, 200), rng.Uniform(80, 250), rng.Uniform(80, 200);  // drawn in order
    const double height = i == 0 ? rng.Uniform(0, 300) : floor - box.half_size.y();
    const double x = rng.Uniform(-500, 500), z = rng.Uniform(900, 1600), yaw = rng.Uniform(-0.8, 0.8);
    box.world_from_box = Eigen::Translation3d(x, i == 0 ? height : floor - box.half_size.y(), z) *
                         Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY());
    scene.boxes.push_back(box);
  }
  Eigen::Vector3d body;
  body << rng.Uniform(-200, 200), rng.Uniform(-100, 100), rng.Uniform(1100, 1400);
  AddBody(scene, body);
  return scene;
}

Camera RigCamera(const CameraIntrinsics& intrinsics, int k) { return SynthCamera(intrinsics, k); }

cv::Mat RenderSensorDepth(const Scene& scene, const Camera& camera, std::uint64_t seed, std::uint64_t stream) {
  const SensorModelOptions sensor;
  const Eigen::Isometry3d camera_from_world = camera.camera_to_reference.inverse();
  const Eigen::Isometry3d projector_from_world = Eigen::Translation3d(-sensor.baseline_mm, 0, 0) * camera_from_world;
  const cv::Mat truth = RaycastScene(scene, camera.intrinsics, camera_from_world);
  const cv::Mat projector = RaycastScene(scene, camera.intrinsics, projector_from_world);
  const cv::Mat shadow = ProjectorShadow(truth, projector, camera.intrinsics, sensor.baseline_mm);
  Rng rng(seed, stream);
  return ApplySensorModel(truth, shadow, cv::Mat(), camera.intrinsics, sensor, rng);
}

Eigen::Isometry3d PerturbPose(const Eigen::Isometry3d& pose, double degrees, double mm, std::uint64_t seed) {
  Rng rng(seed, 99);
  Eigen::Vector3d axis, direction;
  axis << rng.Normal(), rng.Normal(), rng.Normal();  // drawn in order, whatever the compiler
  direction << rng.Normal(), rng.Normal(), rng.Normal();
  axis.normalize();
  direction.normalize();
  Eigen::Isometry3d perturbed = pose;
  perturbed.linear() = Eigen::AngleAxisd(degrees * std::numbers::pi / 180, axis).toRotationMatrix() * pose.linear();
  perturbed.translation() += mm * direction;
  return perturbed;
}

double RotationErrorDegrees(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle() * 180 / std::numbers::pi;
}

double TranslationErrorMm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

}  // namespace handpose::testing
