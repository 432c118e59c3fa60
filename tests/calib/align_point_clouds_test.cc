#include "handpose/calib/align_point_clouds.h"

#include <gtest/gtest.h>

#include "handpose/calib/estimate_normals.h"
#include "handpose/core/error.h"
#include "handpose/core/point_cloud.h"
#include "synthetic_rig.h"

namespace handpose {
namespace {

using testing::PerturbPose;
using testing::RotationErrorDegrees;
using testing::TranslationErrorMm;

std::vector<Eigen::Vector3d> Cloud(const cv::Mat& depth, const CameraIntrinsics& k, int stride) {
  std::vector<Eigen::Vector3d> points;
  for (int v = 0; v < depth.rows; v += stride) {
    for (int u = 0; u < depth.cols; u += stride) {
      const double d = depth.at<float>(v, u);
      if (d > 0) points.push_back(UvdToXyz(k, Eigen::Vector3d(u, v, d)));
    }
  }
  return points;
}

// Noise-free views of a synthetic room from cameras 1 and 2 of synth's rig.
struct TwoViews {
  Camera camera2;
  std::vector<Eigen::Vector3d> source;  // camera 2's points in its own frame
  std::vector<Eigen::Vector3d> target;  // camera 1's
};

TwoViews MakeTwoViews() {
  const CameraIntrinsics k = testing::ScaledNyuIntrinsics(160, 120);
  const Scene scene = testing::CalibrationScene(3);
  TwoViews views;
  views.camera2 = testing::RigCamera(k, 2);
  views.target = Cloud(RaycastScene(scene, k, Eigen::Isometry3d::Identity()), k, 1);
  views.source = Cloud(RaycastScene(scene, k, views.camera2.camera_to_reference.inverse()), k, 2);
  return views;
}

IcpResult AlignWith(const TwoViews& views, IcpMethod method, std::uint64_t seed) {
  const PointKdTree target(views.target);
  const std::vector<Eigen::Vector3d> normals =
      method == IcpMethod::kPointToPoint ? std::vector<Eigen::Vector3d>() : EstimateNormals(target);
  IcpOptions options;
  options.method = method;
  const Eigen::Isometry3d start = PerturbPose(views.camera2.camera_to_reference, 5, 50, seed);
  EXPECT_NEAR(RotationErrorDegrees(start, views.camera2.camera_to_reference), 5, 1e-9);
  return AlignPointClouds(views.source, target, normals, start, options);
}

TEST(AlignPointClouds, ProjectedPointRecoversTheRigFromAPerturbedGuess) {
  const TwoViews views = MakeTwoViews();
  const IcpResult result = AlignWith(views, IcpMethod::kProjectedPoint, 1);
  EXPECT_LT(RotationErrorDegrees(result.source_to_target, views.camera2.camera_to_reference), 0.2);
  EXPECT_LT(TranslationErrorMm(result.source_to_target, views.camera2.camera_to_reference), 2.0);
  EXPECT_TRUE(result.statistics.converged);
  EXPECT_GT(result.statistics.inlier_fraction, 0.3);  // the views overlap in part
  EXPECT_LT(result.statistics.rms_mm, 6.0);
  EXPECT_EQ(static_cast<int>(result.statistics.rms_history_mm.size()), result.statistics.iterations);
  EXPECT_LT(result.statistics.rms_history_mm.back(), result.statistics.rms_history_mm.front());
}

TEST(AlignPointClouds, PointToPlaneRecoversTheRigToo) {
  const TwoViews views = MakeTwoViews();
  const IcpResult result = AlignWith(views, IcpMethod::kPointToPlane, 2);
  EXPECT_LT(RotationErrorDegrees(result.source_to_target, views.camera2.camera_to_reference), 0.2);
  EXPECT_LT(TranslationErrorMm(result.source_to_target, views.camera2.camera_to_reference), 2.0);
  EXPECT_TRUE(result.statistics.converged);
}

// Classic point-to-point ICP closes most of the gap but keeps the sampling bias (header comment).
TEST(AlignPointClouds, PointToPointGetsCloseButNotAsClose) {
  const TwoViews views = MakeTwoViews();
  const IcpResult result = AlignWith(views, IcpMethod::kPointToPoint, 1);
  EXPECT_LT(RotationErrorDegrees(result.source_to_target, views.camera2.camera_to_reference), 1.5);
  EXPECT_LT(TranslationErrorMm(result.source_to_target, views.camera2.camera_to_reference), 10.0);
}

TEST(AlignPointClouds, DeterministicWhateverTheThreadCount) {
  const TwoViews views = MakeTwoViews();
  const PointKdTree target(views.target);
  const std::vector<Eigen::Vector3d> normals = EstimateNormals(target, 10, 1);
  EXPECT_EQ(normals, EstimateNormals(target, 10, 2));
  const Eigen::Isometry3d start = PerturbPose(views.camera2.camera_to_reference, 3, 30, 3);
  IcpOptions one_thread;
  one_thread.num_threads = 1;
  one_thread.max_iterations = 15;
  IcpOptions two_threads = one_thread;
  two_threads.num_threads = 2;
  const IcpResult a = AlignPointClouds(views.source, target, normals, start, one_thread);
  const IcpResult b = AlignPointClouds(views.source, target, normals, start, two_threads);
  EXPECT_EQ(a.source_to_target.matrix(), b.source_to_target.matrix());
  EXPECT_EQ(a.statistics.rms_history_mm, b.statistics.rms_history_mm);
}

TEST(AlignPointClouds, BadInputIsAnError) {
  const TwoViews views = MakeTwoViews();
  const PointKdTree target(views.target);
  const std::vector<Eigen::Vector3d> normals = EstimateNormals(target);
  EXPECT_THROW(AlignPointClouds({}, target, normals, Eigen::Isometry3d::Identity()), Error);
  // The default (projected point) and point-to-plane need normals.
  EXPECT_THROW(AlignPointClouds(views.source, target, {}, Eigen::Isometry3d::Identity()), Error);
  IcpOptions plane;
  plane.method = IcpMethod::kPointToPlane;
  EXPECT_THROW(AlignPointClouds(views.source, target, {}, Eigen::Isometry3d::Identity(), plane), Error);
  // A guess 10 m off: no pair within the distance.
  Eigen::Isometry3d far = views.camera2.camera_to_reference;
  far.translation() += Eigen::Vector3d(10000, 0, 0);
  try {
    AlignPointClouds(views.source, target, normals, far);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("only 0 point pairs"), std::string::npos) << e.what();
  }
  IcpOptions bad;
  bad.trim_fraction = 0;
  EXPECT_THROW(bad.Check(), Error);
  bad = IcpOptions();
  bad.final_max_distance_mm = bad.initial_max_distance_mm * 2;
  EXPECT_THROW(bad.Check(), Error);
}

}  // namespace
}  // namespace handpose
