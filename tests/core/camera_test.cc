#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "handpose/core/camera.h"
#include "handpose/core/camera_file.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"
#include "handpose/core/point_cloud.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

using testing::TempDir;

TEST(Camera, UvdXyzRoundTrip) {
  for (const CameraIntrinsics& camera : {NyuCameraIntrinsics(), Sr305CameraIntrinsics()}) {
    for (const Eigen::Vector3d& uvd : {Eigen::Vector3d(0, 0, 500), Eigen::Vector3d(639, 479, 1999.5),
                                      Eigen::Vector3d(123.25, 301.75, 731)}) {
      EXPECT_LT((XyzToUvd(camera, UvdToXyz(camera, uvd)) - uvd).norm(), 1e-9);
    }
  }
}

TEST(Camera, FollowsTheProjectConventions) {
  const CameraIntrinsics nyu = NyuCameraIntrinsics();
  // The principal point is straight ahead; pixels below it have positive y (y down).
  EXPECT_LT(UvdToXyz(nyu, {320, 240, 800}).head<2>().norm(), 1e-12);
  EXPECT_GT(UvdToXyz(nyu, {320, 400, 800}).y(), 0);
  EXPECT_GT(UvdToXyz(nyu, {500, 240, 800}).x(), 0);
  // The published NYU conversion x = (u - cx) d / fx, y = (v - cy) d / fy with fy = -587.07.
  const Eigen::Vector3d xyz = UvdToXyz(nyu, {169.221, 199.638, 736.417});
  EXPECT_NEAR(xyz.x(), (169.221 - 320) * 736.417 / 588.03, 1e-9);
  EXPECT_NEAR(NyuXyzFromCameraXyz(xyz).y(), (199.638 - 240) * 736.417 / -587.07, 1e-9);
  EXPECT_EQ(CameraXyzFromNyuXyz(NyuXyzFromCameraXyz(xyz)), xyz);
}

TEST(Camera, PresetsAndUnknownNames) {
  EXPECT_EQ(CameraPreset("nyu").intrinsics.fx, 588.03);
  EXPECT_EQ(CameraPreset("sr305").intrinsics.depth_unit_mm, 0.125);
  try {
    CameraPreset("kinect9");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nyu, sr305"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadCamera("/no/such/camera.json"), Error);
}

TEST(CameraFile, RoundTripWithExtrinsics) {
  TempDir dir;
  Camera camera = CameraPreset("sr305");
  camera.name = "side";
  camera.camera_to_reference = Eigen::Translation3d(120, -5, 30) * Eigen::AngleAxisd(0.785398, Eigen::Vector3d::UnitY());
  WriteCameraFile(dir / "side.json", camera);
  const Camera read = LoadCamera((dir / "side.json").string());
  EXPECT_EQ(read.name, "side");
  EXPECT_EQ(read.intrinsics.cx, camera.intrinsics.cx);
  EXPECT_EQ(read.intrinsics.depth_unit_mm, 0.125);
  EXPECT_LT((read.camera_to_reference.matrix() - camera.camera_to_reference.matrix()).norm(), 1e-12);

  WriteCameraRigFile(dir / "rig.json", {CameraPreset("nyu"), camera});
  const std::vector<Camera> rig = ReadCameraRigFile(dir / "rig.json");
  ASSERT_EQ(rig.size(), 2u);
  EXPECT_EQ(rig[1].name, "side");
}

TEST(CameraFile, BadFilesNameTheFieldAndFile) {
  TempDir dir;
  const auto expect_error = [&](const std::string& json, const std::string& fragment) {
    testing::WriteBytes(dir / "cam.json", json);
    try {
      ReadCameraFile(dir / "cam.json");
      ADD_FAILURE() << "no error for " << json;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("cam.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error("{\"fx\": 500", "not valid JSON");
  expect_error(R"({"fx": 500, "fy": 500, "cx": 320, "cy": 240, "width": 640})", "height");
  expect_error(R"({"fx": "wide", "fy": 500, "cx": 320, "cy": 240, "width": 640, "height": 480})", "fx");
  expect_error(R"({"fx": -1, "fy": 500, "cx": 320, "cy": 240, "width": 640, "height": 480})", "focal");
  expect_error(R"({"fx": 1, "fy": 1, "cx": 1, "cy": 1, "width": 6, "height": 4,
                   "camera_to_reference": {"rotation": [2,0,0,0,1,0,0,0,1], "translation_mm": [0,0,0]}})",
               "orthonormal");
  expect_error(R"({"cameras": []})", "non-empty");
  // Finite but absurd, and names that are not names.
  expect_error(R"({"fx": 500, "fy": 500, "cx": 320, "cy": 240, "width": 640000, "height": 480})", "width and height must lie in [1, 16384]");
  expect_error(R"({"fx": 500, "fy": 500, "cx": 320, "cy": 240, "width": 99999999999, "height": 480})", "'width' must be an integer");
  expect_error(R"({"fx": 1e300, "fy": 500, "cx": 320, "cy": 240, "width": 640, "height": 480})", "focal");
  expect_error(R"({"fx": 500, "fy": 500, "cx": 320, "cy": 240, "width": 640, "height": 480, "depth_unit_mm": 1e9})", "depth_unit_mm");
  expect_error(R"({"fx": 1, "fy": 1, "cx": 1, "cy": 1, "width": 6, "height": 4,
                   "camera_to_reference": {"rotation": [1,0,0,0,1,0,0,0,1], "translation_mm": [1e300,0,0]}})",
               "translation within 1e6 mm");
  expect_error(R"({"name": 7, "fx": 500, "fy": 500, "cx": 320, "cy": 240, "width": 640, "height": 480})", "'name' must be");
  expect_error(R"({"name": "../x", "fx": 500, "fy": 500, "cx": 320, "cy": 240, "width": 640, "height": 480})", "'name' must be");
}

TEST(PointCloud, BackProjectsValidPixelsOnly) {
  CameraIntrinsics camera = NyuCameraIntrinsics();
  camera.width = 4;
  camera.height = 3;
  camera.cx = 1.5;
  camera.cy = 1;
  cv::Mat depth(3, 4, CV_16UC1, cv::Scalar(0));
  depth.at<std::uint16_t>(1, 2) = 1000;
  depth.at<std::uint16_t>(2, 0) = 500;
  const std::vector<Eigen::Vector3f> points = DepthToPointCloud(camera, depth);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_LT((points[0].cast<double>() - UvdToXyz(camera, {2, 1, 1000})).norm(), 1e-3);
  EXPECT_LT((points[1].cast<double>() - UvdToXyz(camera, {0, 2, 500})).norm(), 1e-3);

  cv::Mat mask(3, 4, CV_8UC1, cv::Scalar(0));
  mask.at<std::uint8_t>(2, 0) = 255;
  EXPECT_EQ(DepthToPointCloud(camera, depth, mask).size(), 1u);

  const cv::Mat xyz = DepthToXyzImage(camera, depth);
  EXPECT_EQ(xyz.at<cv::Vec3f>(1, 2)[2], 1000.0f);
  EXPECT_EQ(xyz.at<cv::Vec3f>(0, 0)[2], 0.0f);
  EXPECT_THROW(DepthToPointCloud(NyuCameraIntrinsics(), depth), Error);
}

}  // namespace
}  // namespace handpose

namespace handpose {
namespace {

TEST(CameraPresets, ShippedCameraFilesMatchTheBuiltInPresets) {
  for (const std::string& name : CameraPresetNames()) {
    const Camera file = ReadCameraFile(testing::SourceDir() / "data" / "cameras" / (name + ".json"));
    const Camera preset = CameraPreset(name);
    EXPECT_EQ(CameraToJson(file), CameraToJson(preset)) << name;
  }
}

}  // namespace
}  // namespace handpose
