#include "handpose/calib/calibrate_cameras.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "handpose/calib/pivot_rig_pose.h"
#include "handpose/core/error.h"
#include "synthetic_rig.h"

namespace handpose {
namespace {

using testing::PerturbPose;
using testing::RotationErrorDegrees;
using testing::TranslationErrorMm;

// The NYU camera's own size: the disparity quantisation of the sensor model is in pixels, so smaller
// images would quantise depth more coarsely than the real camera does.
constexpr int kWidth = 640;
constexpr int kHeight = 480;

struct Rig {
  std::vector<Camera> cameras;  // the truth, camera 1 first
  std::vector<CalibrationView> views;
};

// Cameras 1 to `cameras` of synth's rig looking at one static scene, `frames` noisy frames each.
Rig MakeRig(std::uint64_t seed, int frames, int cameras = 3, int width = kWidth, int height = kHeight) {
  const CameraIntrinsics k = testing::ScaledNyuIntrinsics(width, height);
  const Scene scene = testing::CalibrationScene(seed);
  Rig rig;
  for (int camera = 1; camera <= cameras; ++camera) {
    rig.cameras.push_back(testing::RigCamera(k, camera));
    CalibrationView view;
    view.camera = rig.cameras.back();
    view.camera.camera_to_reference = Eigen::Isometry3d::Identity();  // not known to the calibration
    for (int f = 0; f < frames; ++f) {
      view.depth_frames.push_back(testing::RenderSensorDepth(scene, rig.cameras.back(), seed,
                                                             static_cast<std::uint64_t>(camera * 100 + f)));
    }
    rig.views.push_back(view);
  }
  return rig;
}

// From a guess 5 degrees and 50 mm off, the extrinsics of cameras 2 and 3 within 0.5 degree and
// 3.5 mm, with the sensor model's noise. The target is 3 mm: 8 of the 10 cameras of seeds 1-5 meet it,
// the worst is 3.33 mm (docs/results.md, "Camera calibration").
TEST(CalibrateCameras, RecoversTheRigFromAPerturbedGuess) {
  for (const std::uint64_t seed : {1u, 2u}) {
    Rig rig = MakeRig(seed, 1);
    for (int k = 1; k <= 2; ++k) {
      rig.views[static_cast<std::size_t>(k)].initial =
          PerturbPose(rig.cameras[static_cast<std::size_t>(k)].camera_to_reference, 5, 50, seed * 10 + static_cast<std::uint64_t>(k));
    }
    const auto start = std::chrono::steady_clock::now();
    const std::vector<CameraCalibration> result = CalibrateCameras(rig.views[0], {rig.views[1], rig.views[2]});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(result.size(), 2u);
    for (int k = 1; k <= 2; ++k) {
      const CameraCalibration& c = result[static_cast<std::size_t>(k - 1)];
      const Eigen::Isometry3d& truth = rig.cameras[static_cast<std::size_t>(k)].camera_to_reference;
      const double rotation = RotationErrorDegrees(c.camera.camera_to_reference, truth);
      const double translation = TranslationErrorMm(c.camera.camera_to_reference, truth);
      std::printf("seed %d camera %d: rotation error %.3f deg, translation error %.2f mm, rms %.2f mm, "
                  "inliers %.3f, %d iterations, %.2f s for the rig\n",
                  static_cast<int>(seed), k + 1, rotation, translation, c.icp.rms_mm, c.icp.inlier_fraction,
                  c.icp.iterations, seconds);
      EXPECT_LT(rotation, 0.5) << "seed " << seed << " camera " << k + 1;
      EXPECT_LT(translation, 3.5) << "seed " << seed << " camera " << k + 1;
      EXPECT_FALSE(c.searched);
      EXPECT_NEAR(c.rotation_change_degrees, 5, 0.5);
      EXPECT_EQ(c.camera.name, rig.cameras[static_cast<std::size_t>(k)].name);
      EXPECT_GT(c.icp.inlier_fraction, 0.3);
    }
  }
}

TEST(CalibrateCameras, SeveralStaticFramesAndTheCoarseSearch) {
  Rig rig = MakeRig(4, 3, 2);
  CalibrationOptions options;
  options.search_subsample = 8;
  // No initial pose: the search over yaws about the pivot finds camera 2's -45 degrees.
  const std::vector<CameraCalibration> result = CalibrateCameras(rig.views[0], {rig.views[1]}, options);
  ASSERT_EQ(result.size(), 1u);
  EXPECT_TRUE(result[0].searched);
  EXPECT_NEAR(result[0].search_yaw_degrees, -45, 15.1);
  EXPECT_LT(RotationErrorDegrees(result[0].camera.camera_to_reference, rig.cameras[1].camera_to_reference), 0.5);
  EXPECT_LT(TranslationErrorMm(result[0].camera.camera_to_reference, rig.cameras[1].camera_to_reference), 3.0);
}

TEST(CalibrateCameras, PresetStartAndDepthCrop) {
  Rig rig = MakeRig(5, 1);
  rig.views[2].initial = PivotRigPose(PresetRigYawDegrees(3), 700);
  CalibrationOptions options;
  options.max_depth_mm = 2500;
  const std::vector<CameraCalibration> result = CalibrateCameras(rig.views[0], {rig.views[2]}, options);
  EXPECT_LT(RotationErrorDegrees(result[0].camera.camera_to_reference, rig.cameras[2].camera_to_reference), 0.5);
  EXPECT_LT(TranslationErrorMm(result[0].camera.camera_to_reference, rig.cameras[2].camera_to_reference), 3.5);
  // The preset is the truth here, so the change is the error.
  EXPECT_LT(result[0].rotation_change_degrees, 0.5);
}

TEST(CalibrateCameras, BadViewsAreErrorsNamingTheCamera) {
  Rig rig = MakeRig(6, 1, 3, 160, 120);
  CalibrationView small = rig.views[1];
  small.depth_frames[0] = cv::Mat(10, 10, CV_16UC1, cv::Scalar(1000));
  try {
    CalibrateCameras(rig.views[0], {small});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("camera2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("10x10"), std::string::npos) << e.what();
  }
  CalibrationView empty = rig.views[2];
  empty.depth_frames[0].setTo(0);
  empty.initial = Eigen::Isometry3d::Identity();
  try {
    CalibrateCameras(rig.views[0], {empty});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("camera3: only 0 depth readings"), std::string::npos) << e.what();
  }
  CalibrationOptions bad;
  bad.pixel_stride = 0;
  EXPECT_THROW(CalibrateCameras(rig.views[0], {rig.views[1]}, bad), Error);
}

}  // namespace
}  // namespace handpose
