#include "handpose/ik/depth_refinement.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"
#include "handpose/ik/make_pose_record.h"
#include "handpose/model/reduced_pose.h"
#include "handpose/model/thicken_hand_mesh.h"
#include "handpose/track/sample_hand_points.h"
#include "testing/libhand_model.h"
#include "testing/reference_rasterizer.h"

namespace handpose {
namespace {

// A pose inside the 23-DOF reduction, palm towards the camera, fingers bent.
PoseCoefficients TruePose() {
  ReducedPose reduced = ReducedPose::Zero();
  reduced.head<3>() << 10, -15, 620;
  reduced.segment<3>(3) << 0.2, -0.25, 0.1;
  reduced[7] = -0.3;
  reduced[12] = -0.5;
  reduced[13] = -0.6;
  reduced[18] = -0.7;
  return ExpandReducedPose(reduced);
}

// The posed model's depth (16-bit mm, as a sensor gives it) and its mask.
void RenderDepth(const HandModel& model, const PoseCoefficients& pose, const CameraIntrinsics& camera, cv::Mat& depth,
                 cv::Mat& mask, double scale = 1.0) {
  Eigen::Matrix3Xf positions;
  model.PoseMesh(pose, scale, positions);
  const cv::Mat rendered = testing::RasterizeDepth(positions, Triangles(model.mesh()), camera);
  rendered.convertTo(depth, CV_16UC1, 1.0, 0.5);
  mask = depth > 0;
}

// The 14 evaluation keypoints of a pose as 2D targets (the heat maps give no depth).
std::vector<IkTarget> ImageTargets(const IkObjective& objective, const PoseCoefficients& pose) {
  const std::vector<Eigen::Vector3d> positions = objective.model().KeypointPositions(pose, 1.0);
  std::vector<IkTarget> targets;
  for (int k : NyuEvaluationKeypoints(objective.model())) {
    IkTarget target;
    target.keypoint = k;
    target.uvd = XyzToUvd(objective.camera(), positions[static_cast<std::size_t>(k)]);
    target.uvd.z() = 0;
    target.has_depth = false;
    targets.push_back(target);
  }
  return targets;
}

double MeanKeypointError(const HandModel& model, const PoseCoefficients& a, const PoseCoefficients& b) {
  const auto pa = model.KeypointPositions(a, 1.0);
  const auto pb = model.KeypointPositions(b, 1.0);
  double sum = 0;
  for (int k : NyuEvaluationKeypoints(model)) {
    sum += (pa[static_cast<std::size_t>(k)] - pb[static_cast<std::size_t>(k)]).norm();
  }
  return sum / 14;
}

TEST(SampleHandPointsTest, ThinsTheMaskAndBackProjects) {
  CameraIntrinsics camera = NyuCameraIntrinsics();
  cv::Mat depth(camera.height, camera.width, CV_16UC1, cv::Scalar(0));
  cv::Mat mask(camera.height, camera.width, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(300, 200, 40, 30)).setTo(255);  // 1,200 pixels, 100 of them without depth
  depth(cv::Rect(300, 200, 40, 30)).setTo(700);
  depth(cv::Rect(300, 200, 40, 30)).row(0).setTo(0);
  depth(cv::Rect(300, 200, 40, 30)).row(1).setTo(0);
  depth(cv::Rect(300, 200, 40, 30)).row(2).colRange(0, 20).setTo(0);
  depth.at<std::uint16_t>(10, 10) = 900;  // depth outside the mask is not the hand's
  std::vector<Eigen::Vector3f> points;
  SampleHandPoints(mask, depth, camera, 128, points);
  // 1,100 candidates, every 9th kept.
  ASSERT_EQ(points.size(), 123u);
  const Eigen::Vector3d first = UvdToXyz(camera, Eigen::Vector3d(320, 202, 700));
  EXPECT_NEAR(points[0].x(), first.x(), 1e-3);
  EXPECT_NEAR(points[0].y(), first.y(), 1e-3);
  EXPECT_FLOAT_EQ(points[0].z(), 700);
  for (const Eigen::Vector3f& p : points) EXPECT_FLOAT_EQ(p.z(), 700);

  SampleHandPoints(mask, depth, camera, 5000, points);
  EXPECT_EQ(points.size(), 1100u);
  mask.setTo(0);
  SampleHandPoints(mask, depth, camera, 128, points);
  EXPECT_TRUE(points.empty());
}

TEST(SampleHandPointsTest, RejectsBadInput) {
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  const cv::Mat depth(camera.height, camera.width, CV_16UC1, cv::Scalar(0));
  const cv::Mat mask(camera.height, camera.width, CV_8UC1, cv::Scalar(0));
  std::vector<Eigen::Vector3f> points;
  EXPECT_THROW(SampleHandPoints(mask, cv::Mat(10, 10, CV_16UC1), camera, 10, points), Error);
  EXPECT_THROW(SampleHandPoints(mask, cv::Mat(depth.size(), CV_32FC1), camera, 10, points), Error);
  EXPECT_THROW(SampleHandPoints(mask, depth, camera, 0, points), Error);
}

TEST(DepthRefinementOptionsTest, AreChecked) {
  DepthRefinementOptions options;
  EXPECT_FALSE(options.enabled());
  options.Check();
  options.point_weight = -1;
  EXPECT_THROW(options.Check(), Error);
  options = {};
  options.point_tolerance_mm = 0;
  EXPECT_THROW(options.Check(), Error);
  options = {};
  options.rounds = 0;
  EXPECT_THROW(options.Check(), Error);
  options = {};
  options.min_scale = 0;
  EXPECT_THROW(options.Check(), Error);
  options = {};
  options.min_scale = 1.2;
  options.max_scale = 1.1;
  EXPECT_THROW(options.Check(), Error);
}

// The default hand at TruePose, rendered at the NYU camera's resolution, and its sampled points.
class DepthRefinementTest : public ::testing::Test {
 protected:
  DepthRefinementTest() {
    RenderDepth(model_, truth_, camera_, depth_, mask_);
    SampleHandPoints(mask_, depth_, camera_, 128, points_);
  }

  double ErrorOf(const DepthRefinementResult& result) const {
    return MeanKeypointError(model_, result.coefficients, truth_);
  }

  const HandModel& model_ = testing::DefaultHandModel();
  const CameraIntrinsics camera_ = NyuCameraIntrinsics();
  const IkObjective objective_{model_, camera_};
  const PoseCoefficients truth_ = TruePose();
  cv::Mat depth_, mask_;
  std::vector<Eigen::Vector3f> points_;
};

// With only 2D targets the depth of the hand is unknown to the IK; the observed surface gives it back.
TEST_F(DepthRefinementTest, RecoversDepthThatImageTargetsCannotGive) {
  ASSERT_GT(points_.size(), 100u);
  PoseCoefficients start = truth_;
  start.head<3>() *= 1.06;  // the same image, 37 mm deeper
  start[coeff::kOrientationX] += 0.1;
  const std::vector<IkTarget> targets = ImageTargets(objective_, truth_);
  DepthRefinementOptions options;
  options.point_weight = 50;
  DepthRefiner refiner(objective_, options);
  const DepthRefinementResult refined = refiner.Refine(targets, points_, cv::Mat(), start, 1.0);
  const double before = MeanKeypointError(model_, start, truth_);
  EXPECT_GT(before, 30);
  EXPECT_LT(ErrorOf(refined), 4) << "before " << before;
  EXPECT_GT(refined.matches, 100);
  EXPECT_GT(refined.iterations, 0);

  // The same start with the refinement's points removed: nothing to match, nothing moves.
  const DepthRefinementResult unmoved = refiner.Refine(targets, {}, cv::Mat(), start, 1.0);
  EXPECT_EQ(unmoved.matches, 0);
  EXPECT_EQ(unmoved.coefficients, start);
}

// Points the model cannot explain (an object beside the hand) barely move a pose that fits.
TEST_F(DepthRefinementTest, OutlyingPointsPullLittle) {
  // A third more points, 15-25 mm in front of the hand's.
  std::vector<Eigen::Vector3f> points = points_;
  for (std::size_t i = 0; i < points_.size(); i += 3) points.push_back(points_[i] * (1.0f - 0.02f - 0.01f * (i % 2)));
  DepthRefinementOptions options;
  options.point_weight = 50;
  DepthRefiner refiner(objective_, options);
  EXPECT_LT(ErrorOf(refiner.Refine(ImageTargets(objective_, truth_), points, cv::Mat(), truth_, 1.0)), 6);
}

// The silhouette term moves joints that lie outside the hand's pixels back in; a distance image of the
// wrong size is refused.
TEST_F(DepthRefinementTest, TheSilhouetteTermKeepsTheJointsOnTheHand) {
  cv::Mat not_hand, distance;
  cv::bitwise_not(mask_, not_hand);
  cv::distanceTransform(not_hand, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  PoseCoefficients start = truth_;
  start[coeff::kPositionX] += 12;  // no keypoint targets: only the depth and the silhouette say where
  const std::vector<IkTarget> no_targets;
  DepthRefinementOptions options;
  options.point_weight = 1;
  const double points_only = ErrorOf(DepthRefiner(objective_, options).Refine(no_targets, points_, cv::Mat(), start, 1.0));
  options.silhouette_weight = 1;
  DepthRefiner refiner(objective_, options);
  const double with_silhouette = ErrorOf(refiner.Refine(no_targets, points_, distance, start, 1.0));
  // Measured: 3.81 mm from the points alone, 3.32 mm with the silhouette (12 mm at the start).
  EXPECT_LT(with_silhouette, 0.95 * points_only);
  EXPECT_LT(points_only, 6);
  EXPECT_THROW(refiner.Refine(no_targets, points_, distance(cv::Rect(0, 0, 100, 100)), start, 1.0), Error);
}

// Rigid: the position and orientation move, the articulation stays the start's to the bit.
TEST_F(DepthRefinementTest, RigidMovesOnlyThePositionAndOrientation) {
  PoseCoefficients start = truth_;
  start[coeff::kPositionX] += 10;
  start[coeff::kOrientationY] += 0.15;
  const std::vector<IkTarget> no_targets;
  DepthRefinementOptions options;
  options.point_weight = 1;
  options.rigid = true;
  options.rounds = 5;
  DepthRefiner refiner(objective_, options);
  const DepthRefinementResult refined = refiner.Refine(no_targets, points_, cv::Mat(), start, 1.0);
  EXPECT_EQ(refined.coefficients.tail<36>(), start.tail<36>());
  const double before = MeanKeypointError(model_, start, truth_);
  EXPECT_LT(ErrorOf(refined), 0.3 * before) << "before " << before;
  EXPECT_NEAR(refined.coefficients[coeff::kOrientationY], truth_[coeff::kOrientationY], 0.05);
}

// fit_scale: a hand 8 % larger than the model, started at scale 1 from the right image positions
// (2D targets, which cannot tell a larger hand from a nearer one), gets its size back from the surface
// and the silhouette; without fit_scale the scale is the one given.
TEST_F(DepthRefinementTest, FitsTheScaleOfTheObservedHand) {
  constexpr double kTrueScale = 1.08;
  cv::Mat depth, mask, not_hand, distance;
  RenderDepth(model_, truth_, camera_, depth, mask, kTrueScale);
  std::vector<Eigen::Vector3f> points;
  SampleHandPoints(mask, depth, camera_, 128, points);
  cv::bitwise_not(mask, not_hand);
  cv::distanceTransform(not_hand, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  std::vector<IkTarget> targets;
  const std::vector<Eigen::Vector3d> positions = model_.KeypointPositions(truth_, kTrueScale);
  for (int k : NyuEvaluationKeypoints(model_)) {
    IkTarget target;
    target.keypoint = k;
    target.uvd = XyzToUvd(camera_, positions[static_cast<std::size_t>(k)]);
    target.uvd.z() = 0;
    target.has_depth = false;
    targets.push_back(target);
  }
  DepthRefinementOptions options;
  options.point_weight = 200;
  options.silhouette_weight = 100;
  options.rounds = 5;
  options.iterations_per_round = 5;
  EXPECT_EQ(DepthRefiner(objective_, options).Refine(targets, points, distance, truth_, 1.0).scale, 1.0);
  options.fit_scale = true;
  DepthRefiner refiner(objective_, options);
  const DepthRefinementResult fitted = refiner.Refine(targets, points, distance, truth_, 1.0);
  EXPECT_NEAR(fitted.scale, kTrueScale, 0.02);  // measured: 1.068
  // The start's scale is clamped into the bounds: with no points to match nothing else moves it.
  options.max_scale = 0.9;
  options.min_scale = 0.8;
  EXPECT_EQ(DepthRefiner(objective_, options).Refine(targets, {}, distance, truth_, 1.0).scale, 0.9);
}

// fit_thickness: a hand whose surface is 4 mm thicker than the model's (ThickenHandMesh), with the
// pose and scale right, gets the thickness back from the surface (the thickness and the hand's depth
// are nearly one direction for the front's points: 5 LM iterations a round reach 2.3 mm, 10 reach
// 3.6); the thickness given is what the surface is matched and scored with.
TEST_F(DepthRefinementTest, FitsTheThicknessOfTheObservedHand) {
  constexpr double kTrueThickness = 4;
  const HandModel thick = ThickenHandMesh(model_, kTrueThickness);
  cv::Mat depth, mask, not_hand, distance;
  RenderDepth(thick, truth_, camera_, depth, mask);
  std::vector<Eigen::Vector3f> points;
  SampleHandPoints(mask, depth, camera_, 256, points);
  cv::bitwise_not(mask, not_hand);
  cv::distanceTransform(not_hand, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const std::vector<IkTarget> targets = ImageTargets(objective_, truth_);
  DepthRefinementOptions options;
  options.point_weight = 200;
  options.silhouette_weight = 100;
  options.rounds = 5;
  options.iterations_per_round = 10;
  EXPECT_EQ(DepthRefiner(objective_, options).Refine(targets, points, distance, truth_, 1.0, 2.0).thickness_mm, 2.0);
  options.fit_thickness = true;
  DepthRefiner refiner(objective_, options);
  const DepthRefinementResult fitted = refiner.Refine(targets, points, distance, truth_, 1.0);
  EXPECT_NEAR(fitted.thickness_mm, kTrueThickness, 0.6);  // measured: 3.59
  EXPECT_NEAR(fitted.scale, 1.0, 1e-12) << "the scale is not fitted";
  EXPECT_LT(MeanKeypointError(model_, fitted.coefficients, truth_), 3.0);
  // The surface is explained better at the true thickness than at the model's own.
  EXPECT_LT(refiner.SurfaceCost(points, distance, truth_, 1.0, kTrueThickness),
            0.5 * refiner.SurfaceCost(points, distance, truth_, 1.0, 0.0));
  // Clamped into the bounds; outside (-10, 10) the options and the call are errors.
  options.max_thickness_mm = 1;
  EXPECT_EQ(DepthRefiner(objective_, options).Refine(targets, {}, distance, truth_, 1.0, 5.0).thickness_mm, 1.0);
  options.max_thickness_mm = 10;
  EXPECT_THROW(DepthRefiner(objective_, options), Error);
  EXPECT_THROW(refiner.Refine(targets, points, distance, truth_, 1.0, -10.0), Error);
}

// The outline term: depth 3 mm nearer than the hand that cast the mask, with the keypoints' targets at
// the hand's true depth (a sensor's offset, or targets read at the wrong depth), is explained in part
// by a thicker surface; the model's rim kept inside the mask holds the thickness near the hand's own.
TEST_F(DepthRefinementTest, TheOutlineKeepsTheThicknessToTheHandsWidth) {
  cv::Mat depth, mask, not_hand, distance;
  RenderDepth(model_, truth_, camera_, depth, mask);
  cv::Mat nearer;
  depth.convertTo(nearer, CV_16UC1, 1.0, -3.0);
  nearer.setTo(0, mask == 0);
  std::vector<Eigen::Vector3f> points;
  SampleHandPoints(mask, nearer, camera_, 256, points);
  cv::bitwise_not(mask, not_hand);
  cv::distanceTransform(not_hand, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  // The keypoints' targets hold the hand at its true depth.
  std::vector<IkTarget> targets = ImageTargets(objective_, truth_);
  const std::vector<Eigen::Vector3d> positions = model_.KeypointPositions(truth_, 1.0);
  for (IkTarget& target : targets) {
    target.uvd.z() = positions[static_cast<std::size_t>(target.keypoint)].z();
    target.has_depth = true;
  }
  DepthRefinementOptions options;
  options.point_weight = 200;
  options.silhouette_weight = 200;
  options.rounds = 5;
  options.iterations_per_round = 10;
  options.fit_thickness = true;
  const double without = DepthRefiner(objective_, options).Refine(targets, points, distance, truth_, 1.0).thickness_mm;
  options.outline_weight = 200;
  const double with = DepthRefiner(objective_, options).Refine(targets, points, distance, truth_, 1.0).thickness_mm;
  EXPECT_GT(without, 0.6);                   // measured: 0.95 mm
  EXPECT_LT(std::abs(with), 0.3 * without);  // measured: 0.13 mm
  options.outline_vertices = 0;
  EXPECT_THROW(options.Check(), Error);
  options.outline_vertices = 96;
  options.outline_slack_px = -1;
  EXPECT_THROW(options.Check(), Error);
}

// SurfaceCost: the pose that made the depth explains it best; a pose moved deeper or turned costs
// more; a point with no match costs the saturated tau^2; the silhouette term adds little at the truth
// and more for a pose beside the mask.
TEST_F(DepthRefinementTest, SurfaceCostIsLeastAtThePoseThatMadeTheDepth) {
  DepthRefinementOptions options;
  options.point_weight = 2;
  options.point_tolerance_mm = 10;
  DepthRefiner refiner(objective_, options);
  EXPECT_EQ(refiner.SurfaceCost({}, cv::Mat(), truth_, 1.0), 0);
  const double at_truth = refiner.SurfaceCost(points_, cv::Mat(), truth_, 1.0);
  PoseCoefficients deeper = truth_;
  deeper[coeff::kPositionZ] += 8;
  PoseCoefficients turned = truth_;
  turned[coeff::kOrientationY] += 0.3;
  const double at_deeper = refiner.SurfaceCost(points_, cv::Mat(), deeper, 1.0);
  const double at_turned = refiner.SurfaceCost(points_, cv::Mat(), turned, 1.0);
  // The rendered surface lies within a vertex's spacing of the mesh, well inside tau.
  EXPECT_LT(at_truth, 0.1 * options.point_weight * 100);
  EXPECT_GT(at_deeper, 10 * at_truth);  // measured: 1.2 at the truth, 44 deeper, 42 turned
  EXPECT_GT(at_turned, 10 * at_truth);
  // Every point beyond max_match_distance_mm (30 mm): each costs tau^2, times the weight.
  PoseCoefficients far = truth_;
  far[coeff::kPositionZ] += 200;
  EXPECT_NEAR(refiner.SurfaceCost(points_, cv::Mat(), far, 1.0), options.point_weight * 100, 1e-9);

  cv::Mat not_hand, distance;
  cv::bitwise_not(mask_, not_hand);
  cv::distanceTransform(not_hand, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  options.silhouette_weight = 5;
  DepthRefiner with_silhouette(objective_, options);
  EXPECT_NEAR(with_silhouette.SurfaceCost(points_, distance, truth_, 1.0), at_truth, 0.05 * at_truth + 1e-6);
  PoseCoefficients beside = truth_;
  beside[coeff::kPositionX] += 40;  // off the mask, and off the points
  EXPECT_GT(with_silhouette.SurfaceCost(points_, distance, beside, 1.0),
            refiner.SurfaceCost(points_, cv::Mat(), beside, 1.0) + 1);
}

}  // namespace
}  // namespace handpose
