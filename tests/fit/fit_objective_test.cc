#include "handpose/fit/fit_objective.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fit_test_scene.h"
#include "handpose/core/error.h"
#include "handpose/fit/mask_observed_depth.h"
#include "handpose/model/pose_coefficients.h"
#include "testing/libhand_model.h"

namespace handpose {
namespace {

class FitObjectiveTest : public ::testing::Test {
 protected:
  FitObjectiveTest() : renderer_(context_, testing::DefaultHandModel(), testing::HandOnlyRendererOptions()) {}
  EglContext context_;
  DepthRenderer renderer_;
  CameraIntrinsics camera_ = testing::HalfNyuCamera();
};

TEST_F(FitObjectiveTest, DataTermIsTheMeanClampedErrorPerHandPixel) {
  const PoseCoefficients truth = testing::TestHandPose();
  testing::RenderedFrame frame = testing::RenderFrame(renderer_, truth, camera_);
  // Observed 8 mm behind the model everywhere on the hand: the data term at the truth is ~8 mm (tile
  // sampling misses a little at the silhouette), and with a 5 mm clamp ~5 mm.
  cv::Mat shifted = frame.depth.clone();
  shifted.setTo(0, frame.mask == 0);
  cv::add(shifted, cv::Scalar(8), shifted, frame.mask);
  Camera camera;
  camera.intrinsics = camera_;
  FitObjectiveOptions options;
  options.mask_margin_mm = 0;
  options.prior_weight = 0;
  options.interpenetration_weight = 0;
  options.single_view_interpenetration_weight = 0;
  FitObjective objective(context_, testing::DefaultHandModel(), {camera}, options);
  objective.SetFrame({shifted}, {frame.mask});
  EXPECT_NEAR(objective.EvaluateTerms(truth).data, 8.0, 0.8);
  // A pose 30 mm to the side is worse, and Evaluate agrees with EvaluateTerms.
  PoseCoefficients moved = truth;
  moved[coeff::kPositionX] += 30;
  Eigen::MatrixXd particles(kPoseCoefficientCount, 2);
  particles.col(0) = truth;
  particles.col(1) = moved;
  Eigen::VectorXd values;
  objective.Evaluate(particles, values);
  EXPECT_GT(values[1], values[0] + 2);
  EXPECT_NEAR(values[0], objective.EvaluateTerms(truth).total, 1e-4);

  options.clamp_mm = 5;
  FitObjective clamped(context_, testing::DefaultHandModel(), {camera}, options);
  clamped.SetFrame({shifted}, {frame.mask});
  EXPECT_NEAR(clamped.EvaluateTerms(truth).data, 5.0, 0.5);

  // A wall behind the hand: a model drawn over it (in front of it) pays the clamp for every pixel
  // there, so the moved pose costs more than with no readings around the hand.
  cv::Mat with_wall = shifted.clone();
  with_wall.setTo(1500, frame.mask == 0);
  FitObjective walled(context_, testing::DefaultHandModel(), {camera}, options);
  walled.SetFrame({with_wall}, {frame.mask});
  Eigen::VectorXd walled_values;
  walled.Evaluate(particles, walled_values);
  clamped.Evaluate(particles, values);
  EXPECT_NEAR(walled_values[0], values[0], 0.3);
  EXPECT_GT(walled_values[1], values[1] + 1);
}

TEST_F(FitObjectiveTest, PriorAndInterpenetrationTermsAreTheModelsWeighted) {
  const PoseCoefficients truth = testing::TestHandPose();
  const testing::RenderedFrame frame = testing::RenderFrame(renderer_, truth, camera_);
  Camera camera;
  camera.intrinsics = camera_;
  FitObjectiveOptions options;
  options.prior_weight = 2;
  options.single_view_interpenetration_weight = 0.5;  // one camera sees the hand
  options.interpenetration_weight = 0.1;
  FitObjective objective(context_, testing::DefaultHandModel(), {camera}, options);
  objective.SetFrame({frame.depth}, {frame.mask});
  PoseCoefficients bent = truth;
  bent[coeff::FingerKnuckleMid(2)] = -3.0;  // past its bound
  bent[coeff::FingerRootTheta(2)] = 0.6;    // into the neighbour
  const FitObjectiveTerms terms = objective.EvaluateTerms(bent);
  EXPECT_NEAR(terms.prior, 2 * BoundPenalty(bent), 1e-9);
  EXPECT_GT(terms.prior, 0);
  EXPECT_NEAR(terms.interpenetration, 0.5 * testing::DefaultHandModel().InterpenetrationPenalty(bent), 1e-9);
  EXPECT_NEAR(terms.total, terms.data + terms.prior + terms.interpenetration, 1e-9);
  // Two cameras that see the hand: P(C) takes the weight for several views.
  FitObjective two_views(context_, testing::DefaultHandModel(), {camera, camera}, options);
  two_views.SetFrame({frame.depth, frame.depth}, {frame.mask, frame.mask});
  EXPECT_EQ(two_views.interpenetration_weight(), 0.1);
  EXPECT_NEAR(two_views.EvaluateTerms(bent).interpenetration, 0.1 * testing::DefaultHandModel().InterpenetrationPenalty(bent), 1e-9);
  // ... and one of them with an empty mask leaves a single view.
  two_views.SetFrame({frame.depth, frame.depth}, {frame.mask, cv::Mat::zeros(frame.mask.size(), CV_8UC1)});
  EXPECT_EQ(two_views.interpenetration_weight(), 0.5);
}

TEST_F(FitObjectiveTest, TheTemporalTermCountsAngleStepsInTenthsOfTheirRange) {
  const PoseCoefficients truth = testing::TestHandPose();
  const testing::RenderedFrame frame = testing::RenderFrame(renderer_, truth, camera_);
  Camera camera;
  camera.intrinsics = camera_;
  FitObjectiveOptions options;
  options.temporal_weight = 0.5;
  FitObjective objective(context_, testing::DefaultHandModel(), {camera}, options);
  objective.SetFrame({frame.depth}, {frame.mask});
  PoseCoefficients stepped = truth;
  stepped[coeff::kPositionX] += 20;       // the global pose is free
  stepped[coeff::kOrientationY] += 0.3;
  const int finger = coeff::FingerPhi(1);
  const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(finger)];
  stepped[finger] += 0.2 * (info.upper - info.lower);  // two tenths: 2^2
  EXPECT_EQ(objective.TemporalPenalty(stepped), 0) << "no anchor, no term";
  objective.SetTemporalAnchor(truth);
  EXPECT_EQ(objective.TemporalPenalty(truth), 0);
  EXPECT_NEAR(objective.TemporalPenalty(stepped), 4.0, 1e-9);
  const FitObjectiveTerms terms = objective.EvaluateTerms(stepped);
  EXPECT_NEAR(terms.temporal, 2.0, 1e-9);
  EXPECT_NEAR(terms.total, terms.data + terms.prior + terms.interpenetration + terms.temporal, 1e-9);
  Eigen::VectorXd values;
  objective.Evaluate(Eigen::MatrixXd(stepped), values);
  EXPECT_NEAR(values[0], terms.total, 1e-4);
  objective.ClearTemporalAnchor();
  EXPECT_EQ(objective.EvaluateTerms(stepped).temporal, 0);
  PoseCoefficients broken = truth;
  broken[finger] = std::nan("");
  EXPECT_THROW(objective.SetTemporalAnchor(broken), Error);
}

// A swarm's batch is drawn by 1-3 threads (the caller's and render threads, each its share of the
// poses): F is the same to the bit whatever the number, for two cameras and batches of 64 and fewer.
TEST_F(FitObjectiveTest, TheValuesDoNotDependOnTheNumberOfRenderThreads) {
  const PoseCoefficients truth = testing::TestHandPose();
  Camera front;
  front.intrinsics = camera_;
  Camera side = front;
  side.camera_to_reference = Eigen::Translation3d(-180, 0, 80) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY());
  const testing::RenderedFrame front_frame = testing::RenderFrame(renderer_, truth, camera_);
  {
    // The side camera's view of the same pose.
    DepthRenderer side_renderer(context_, testing::DefaultHandModel(), testing::HandOnlyRendererOptions());
    TileLayout layout;
    layout.camera = camera_;
    layout.camera_from_model = side.camera_to_reference.inverse();
    layout.tiles_per_row = 1;
    side_renderer.RenderTiles(std::span<const PoseCoefficients>(&truth, 1), 1.0, layout);
    const cv::Mat side_depth = side_renderer.ReadTiles();
    testing::RenderedFrame side_frame;
    side_depth.convertTo(side_frame.depth, CV_16UC1);
    side_frame.mask = side_depth > 0;
    ASSERT_GT(cv::countNonZero(side_frame.mask), 200) << "the side camera sees the hand";
    Eigen::MatrixXd particles(kPoseCoefficientCount, 70);
    for (int i = 0; i < 70; ++i) {
      PoseCoefficients pose = truth;
      pose[coeff::kPositionX] += 0.4 * (i % 9) - 1.6;
      pose[coeff::FingerPhi(i % 4)] += 0.02 * i;
      particles.col(i) = pose;
    }
    std::vector<Eigen::VectorXd> values;
    for (int threads = 1; threads <= 3; ++threads) {
      FitObjectiveOptions options;
      options.render_threads = threads;
      FitObjective objective(context_, testing::DefaultHandModel(), {front, side}, options);
      EXPECT_EQ(objective.render_threads(), threads);
      objective.SetFrame({front_frame.depth, side_frame.depth}, {front_frame.mask, side_frame.mask});
      ASSERT_EQ(objective.active_cameras(), 2);
      values.emplace_back();
      objective.Evaluate(particles, values.back());
      values.emplace_back();
      objective.Evaluate(particles.leftCols(12), values.back());  // 12 poses: two shares of 6 or one
    }
    for (int threads = 2; threads <= 3; ++threads) {
      EXPECT_EQ(values[0], values[static_cast<std::size_t>(2 * threads - 2)]) << threads << " threads, 70 poses";
      EXPECT_EQ(values[1], values[static_cast<std::size_t>(2 * threads - 1)]) << threads << " threads, 12 poses";
    }
    EXPECT_GT(values[0].maxCoeff(), values[0][40] + 0.5) << "the poses differ in F";
  }
  FitObjectiveOptions bad;
  bad.render_threads = -1;
  EXPECT_THROW(bad.Check(), Error);
  bad.render_threads = 9;
  EXPECT_THROW(bad.Check(), Error);
}

TEST_F(FitObjectiveTest, BadFramesAreErrors) {
  Camera camera;
  camera.intrinsics = camera_;
  FitObjective objective(context_, testing::DefaultHandModel(), {camera});
  const cv::Mat depth(camera_.height, camera_.width, CV_16UC1, cv::Scalar(700));
  const cv::Mat empty_mask(camera_.height, camera_.width, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(objective.SetFrame({depth}, {empty_mask}), Error);  // no hand
  EXPECT_THROW(objective.SetFrame({depth, depth}, {empty_mask, empty_mask}), Error);  // 2 frames, 1 camera
  const cv::Mat wrong_size(10, 10, CV_16UC1, cv::Scalar(700));
  EXPECT_THROW(objective.SetFrame({wrong_size}, {cv::Mat(10, 10, CV_8UC1, cv::Scalar(255))}), Error);
  Eigen::VectorXd values;
  EXPECT_THROW(objective.Evaluate(Eigen::MatrixXd::Zero(kPoseCoefficientCount, 1), values), Error);  // no frame
}

TEST(MaskObservedDepth, KeepsDepthNearTheHandAndGrowsTheRegion) {
  const CameraIntrinsics camera = testing::HalfNyuCamera();
  cv::Mat depth(camera.height, camera.width, CV_16UC1, cv::Scalar(900));
  cv::Mat mask(depth.size(), CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(100, 80, 40, 40)).setTo(255);
  depth(cv::Rect(100, 80, 40, 40)).setTo(600);
  // 30 mm at 600 mm with fx = 294 is ~15 pixels.
  const ObservedHand observed = MaskObservedDepth(depth, mask, camera, 30, 0.25);
  EXPECT_EQ(observed.hand_pixels, 1600);
  EXPECT_EQ(observed.median_depth_mm, 600);
  EXPECT_EQ(observed.depth.at<float>(100, 150), -870);  // 10 px right of the mask, but 300 mm behind
  depth(cv::Rect(140, 80, 40, 40)).setTo(620);                 // an "arm" beside the hand
  const ObservedHand with_arm = MaskObservedDepth(depth, mask, camera, 30, 0.25);
  EXPECT_EQ(with_arm.depth.at<float>(100, 150), 620);  // 10 px right, 20 mm behind: kept
  EXPECT_EQ(with_arm.depth.at<float>(100, 170), -590);  // 30 px right: not the hand
  depth(cv::Rect(0, 0, 20, 20)).setTo(400);                   // something in front of the hand
  EXPECT_EQ(MaskObservedDepth(depth, mask, camera, 30, 0.25).depth.at<float>(5, 5), -370);
  EXPECT_EQ(observed.region, cv::Rect(90, 70, 60, 60));
}

}  // namespace
}  // namespace handpose
