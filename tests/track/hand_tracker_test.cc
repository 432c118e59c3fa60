// The pipeline end to end on a rendered hand: a one-leaf forest (every pixel with depth is hand), an
// untrained 14-keypoint network and the default hand. What can be checked without trained models:
// the crop lands on the hand, every stage runs and is timed, frames without a hand are reported as
// such, bad frames are errors, and the result does not depend on the thread count.
#include "handpose/track/hand_tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "handpose/convnet/make_convnet_model.h"
#include "handpose/core/error.h"
#include "handpose/ik/make_pose_record.h"
#include "handpose/model/mirror_hand_model.h"
#include "handpose/model/mirror_pose_coefficients.h"
#include "handpose/model/thicken_hand_mesh.h"
#include "handpose/render/depth_renderer.h"
#include "handpose/render/egl_context.h"
#include "handpose/track/multi_hand_tracker.h"
#include "handpose/track/side_deciding_tracker.h"
#include "testing/libhand_model.h"
#include "testing/small_camera.h"

namespace handpose {
namespace {

DecisionForest EverythingIsHand() {
  DecisionTree tree;
  tree.nodes.resize(1);
  tree.nodes[0].hand_probability = 1.0f;
  return DecisionForest({tree});
}

ConvNetModel UntrainedNetwork() {
  ConvNetModel model = MakeUntrainedConvNetModel(SmallArchitecture(), 14);
  model.parameters = InitializeParameters<float>(model.architecture, 7);
  return model;
}

// A network whose every heat map is the same blob (zero weights, the blob in the last bias): each pass
// puts every keypoint at the same place of its crop, wherever the crop is.
ConvNetModel FixedBlobNetwork() {
  ConvNetModel model = UntrainedNetwork();
  for (std::vector<float>& tensor : model.parameters.tensors) std::fill(tensor.begin(), tensor.end(), 0.0f);
  std::vector<float>& bias = model.parameters.tensors.back();
  const int size = model.architecture.heatmap_size;
  for (int k = 0; k < model.architecture.heatmaps; ++k) {
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        const double d2 = (x - 1.4) * (x - 1.4) + (y - 1.7) * (y - 1.7);
        bias[static_cast<std::size_t>((k * size + y) * size + x)] = static_cast<float>(std::exp(-d2 / (2 * 0.8 * 0.8)));
      }
    }
  }
  return model;
}

PoseCoefficients HandPose(double x) {
  PoseCoefficients pose = PoseCoefficients::Zero();
  pose[coeff::kPositionX] = x;
  pose[coeff::kPositionY] = -10;
  pose[coeff::kPositionZ] = 600;
  pose[coeff::kOrientationX] = 0.2;
  pose[coeff::FingerKnuckleMid(1)] = -0.6;
  return pose;
}

class HandTrackerTest : public ::testing::Test {
 protected:
  HandTrackerTest() : renderer_(context_, testing::DefaultHandModel(), HiddenForearm()) {
    for (double x : {0.0, 4.0, 8.0}) {
      cv::Mat depth;
      renderer_.Render(HandPose(x), 1.0, camera_).convertTo(depth, CV_16UC1);
      frames_.push_back(depth);
    }
  }
  static DepthRendererOptions HiddenForearm() {
    DepthRendererOptions options;
    options.hidden_joints = {"carpals"};
    return options;
  }
  static HandTrackerOptions SmallOptions() {
    HandTrackerOptions options;
    options.forest.stride = 1;
    options.mask.min_blob_pixels = 20;
    options.center.min_pixels = 20;
    options.min_confidence = 0;
    options.scale_frames = 2;
    options.ik.swarm_size = 8;
    options.ik.generations = 5;
    return options;
  }

  // The true image positions of the 14 evaluation keypoints in frame f (0-based).
  std::vector<KeypointObservation> TrueKeypoints(std::size_t f, double scale = 1.0) const {
    return KeypointsOf(HandPose(4.0 * static_cast<double>(f)), scale);
  }
  // Mean 3D distance (mm) between two poses' 14 evaluation keypoints.
  static double KeypointErrorMm(const PoseCoefficients& pose, const PoseCoefficients& truth) {
    const HandModel& model = testing::DefaultHandModel();
    const std::vector<Eigen::Vector3d> fitted = model.KeypointPositions(pose, 1.0);
    const std::vector<Eigen::Vector3d> expected = model.KeypointPositions(truth, 1.0);
    double sum = 0;
    for (int k : NyuEvaluationKeypoints(model)) {
      sum += (fitted[static_cast<std::size_t>(k)] - expected[static_cast<std::size_t>(k)]).norm();
    }
    return sum / 14;
  }
  // The same of any pose.
  std::vector<KeypointObservation> KeypointsOf(const PoseCoefficients& pose, double scale = 1.0) const {
    const HandModel& model = testing::DefaultHandModel();
    const std::vector<int> evaluation = NyuEvaluationKeypoints(model);
    const std::vector<Eigen::Vector3d> positions = model.KeypointPositions(pose, scale);
    std::vector<KeypointObservation> given(evaluation.size());
    for (std::size_t k = 0; k < evaluation.size(); ++k) {
      given[k].uv = XyzToUvd(camera_, positions[static_cast<std::size_t>(evaluation[k])]).head<2>();
    }
    return given;
  }

  const CameraIntrinsics camera_ = testing::SmallNyuCamera(2);
  const EglContext context_;
  DepthRenderer renderer_;
  std::vector<cv::Mat> frames_;
  const DecisionForest forest_ = EverythingIsHand();
  const ConvNetModel network_ = UntrainedNetwork();
};

TEST_F(HandTrackerTest, CropsTheHandAndTimesEveryStage) {
  HandTrackerOptions options = SmallOptions();
  options.recenter_crop = false;  // the untrained network's peaks would move the crop anywhere
  HandTracker tracker(forest_, network_, testing::DefaultHandModel(), camera_, options);
  const TrackedFrame& result = tracker.Track(frames_[0], 1);
  // The crop is centred on the hand's pixels.
  const cv::Mat hand = frames_[0] > 0;
  const cv::Moments moments = cv::moments(hand, true);
  EXPECT_NEAR(result.crop.center_u, moments.m10 / moments.m00, 1.0);
  EXPECT_NEAR(result.crop.center_v, moments.m01 / moments.m00, 1.0);
  EXPECT_NEAR(result.crop.center_depth_mm, 600, 40);
  // The clean-up's median filter trims the silhouette a little and closes gaps between fingers.
  EXPECT_GT(cv::countNonZero(result.mask & hand), 0.9 * cv::countNonZero(hand));
  EXPECT_LT(cv::countNonZero(result.mask & ~hand), 0.03 * cv::countNonZero(hand));
  EXPECT_EQ(result.heatmaps.size(), 14u * 16u);
  EXPECT_EQ(result.peaks.size(), 14u);
  ASSERT_TRUE(result.hand_found) << result.note;
  ASSERT_EQ(result.record.keypoints.size(), 14u);
  for (const PoseRecordKeypoint& keypoint : result.record.keypoints) EXPECT_TRUE(keypoint.uvd.allFinite());
  std::vector<std::string> stages;
  for (const auto& [stage, ms] : result.record.timings_ms) {
    stages.push_back(stage);
    EXPECT_GE(ms, 0) << stage;
  }
  for (const char* stage : {"forest", "mask", "preprocess", "convnet", "targets", "ik", "total"}) {
    EXPECT_NE(std::find(stages.begin(), stages.end(), stage), stages.end()) << stage;
  }
}

TEST_F(HandTrackerTest, TestTimeCropsAverageThePassesKeypoints) {
  const ConvNetModel network = FixedBlobNetwork();
  double depth_mm = 0;
  const auto target_uv = [&](int crops) {
    HandTrackerOptions options = SmallOptions();
    options.recenter_crop = false;
    options.test_time_crops = crops;
    HandTracker tracker(forest_, network, testing::DefaultHandModel(), camera_, options);
    const TrackedFrame& result = tracker.Track(frames_[0], 1);
    EXPECT_TRUE(result.hand_found) << result.note;
    depth_mm = result.crop.center_depth_mm;
    std::vector<Eigen::Vector2d> uv;
    for (const IkTarget& target : result.targets) uv.push_back(target.uvd.head<2>());
    return uv;
  };
  const std::vector<Eigen::Vector2d> single = target_uv(1);
  const std::vector<Eigen::Vector2d> symmetric = target_uv(3);  // shifted by (+s, +s) and (-s, -s)
  const std::vector<Eigen::Vector2d> one_sided = target_uv(2);  // by (+s, +s) only
  ASSERT_EQ(single.size(), 14u);
  ASSERT_EQ(symmetric.size(), 14u);
  ASSERT_EQ(one_sided.size(), 14u);
  const double half_shift_px = 0.5 * HandTrackerOptions().test_time_shift_mm * camera_.fx / depth_mm;
  EXPECT_GT(half_shift_px, 0.1);
  for (std::size_t k = 0; k < single.size(); ++k) {
    EXPECT_NEAR((symmetric[k] - single[k]).norm(), 0, 1e-6) << k;
    EXPECT_NEAR(one_sided[k].x() - single[k].x(), half_shift_px, 1e-6) << k;
    EXPECT_NEAR(one_sided[k].y() - single[k].y(), half_shift_px, 1e-6) << k;
  }
  HandTrackerOptions bad = SmallOptions();
  bad.test_time_crops = 6;
  EXPECT_THROW(bad.Check(), Error);
  bad.test_time_crops = 0;
  EXPECT_THROW(bad.Check(), Error);
}

TEST_F(HandTrackerTest, AnEnsembleTracksWithItsMembersMeanHeatMaps) {
  const ConvNetModel blob = FixedBlobNetwork();
  HandTrackerOptions options = SmallOptions();
  options.recenter_crop = false;  // every tracker crops the same place: the mask's
  const auto heatmaps = [&](std::span<const ConvNetModel* const> networks) {
    HandTracker tracker(forest_, networks, testing::DefaultHandModel(), camera_, options);
    return tracker.Track(frames_[0], 1).heatmaps;
  };
  const ConvNetModel* const untrained[] = {&network_};
  const ConvNetModel* const fixed[] = {&blob};
  const ConvNetModel* const both[] = {&network_, &blob};
  const std::vector<float> first = heatmaps(untrained), second = heatmaps(fixed), mean = heatmaps(both);
  ASSERT_EQ(mean.size(), first.size());
  ASSERT_EQ(second.size(), first.size());
  for (std::size_t i = 0; i < mean.size(); ++i) EXPECT_NEAR(mean[i], 0.5f * (first[i] + second[i]), 1e-6f) << i;
  const ConvNetModel three_maps = [] {
    ConvNetModel model = MakeUntrainedConvNetModel(SmallArchitecture(), 3);
    model.parameters = InitializeParameters<float>(model.architecture, 1);
    return model;
  }();
  const ConvNetModel* const mismatched[] = {&network_, &three_maps};
  EXPECT_THROW(HandTracker(forest_, mismatched, testing::DefaultHandModel(), camera_, options), Error);
}

TEST_F(HandTrackerTest, ReportsFramesWithoutAHandAndRejectsBadFrames) {
  HandTracker tracker(forest_, network_, testing::DefaultHandModel(), camera_, SmallOptions());
  const cv::Mat empty(camera_.height, camera_.width, CV_16UC1, cv::Scalar(0));
  const TrackedFrame& none = tracker.Track(empty, 1);
  EXPECT_FALSE(none.hand_found);
  EXPECT_NE(none.note.find("no hand"), std::string::npos) << none.note;
  EXPECT_TRUE(tracker.Track(frames_[0], 2).hand_found) << "the run goes on after an empty frame";
  const cv::Mat wrong_size(camera_.height + 1, camera_.width, CV_16UC1, cv::Scalar(600));
  try {
    tracker.Track(wrong_size, 3);
    FAIL() << "a frame of the wrong size was taken";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("frame 3"), std::string::npos) << error.what();
  }
  NetworkArchitecture three_maps = SmallArchitecture();
  ConvNetModel wrong_network = MakeUntrainedConvNetModel(three_maps, 3);
  wrong_network.parameters = InitializeParameters<float>(wrong_network.architecture, 1);
  EXPECT_THROW(HandTracker(forest_, wrong_network, testing::DefaultHandModel(), camera_, SmallOptions()), Error);
}

TEST_F(HandTrackerTest, FitsGivenKeypointsWithTheDepthLookedUpInTheFrame) {
  HandTrackerOptions options = SmallOptions();
  options.estimate_scale = false;  // the frames' hand is of scale 1
  options.ik.swarm_size = 16;
  options.ik.generations = 20;
  HandTracker tracker(forest_, network_, testing::DefaultHandModel(), camera_, options);
  const HandModel& model = testing::DefaultHandModel();
  const std::vector<int> evaluation = NyuEvaluationKeypoints(model);
  for (std::size_t f = 0; f < frames_.size(); ++f) {
    const PoseCoefficients truth = HandPose(4.0 * static_cast<double>(f));
    const std::vector<Eigen::Vector3d> positions = model.KeypointPositions(truth, 1.0);
    const std::vector<KeypointObservation> given = TrueKeypoints(f);
    const TrackedFrame& result = tracker.TrackWithKeypoints(frames_[f], static_cast<int>(f) + 1, given);
    ASSERT_TRUE(result.hand_found) << result.note;
    EXPECT_TRUE(result.heatmaps.empty()) << "the network does not run";
    double error_px = 0, error_mm = 0;
    for (std::size_t k = 0; k < evaluation.size(); ++k) {
      const Eigen::Vector3d& fitted = result.record.keypoints[k].uvd;
      const Eigen::Vector3d true_xyz = positions[static_cast<std::size_t>(evaluation[k])];
      error_px += (fitted.head<2>() - given[k].uv).norm();
      error_mm += (UvdToXyz(camera_, fitted) - true_xyz).norm();
    }
    // Measured with a 10 mm offset for every keypoint: 1.2-1.3 px and 5-5.3 mm.
    EXPECT_LT(error_px / 14, 2.0) << "frame " << f + 1;
    EXPECT_LT(error_mm / 14, 8.0) << "frame " << f + 1;
  }
  EXPECT_THROW(tracker.TrackWithKeypoints(frames_[0], 4, std::vector<KeypointObservation>(3)), Error);
}

// Frames are millimetres whatever the sensor's unit (it is applied when they are read): a camera with
// the SR305's 0.125 mm unit tracks them as one of 1 mm does.
TEST_F(HandTrackerTest, FramesAreMillimetresWhateverTheCamerasDepthUnit) {
  HandTrackerOptions options = SmallOptions();
  options.estimate_scale = false;
  CameraIntrinsics eighth = camera_;
  eighth.depth_unit_mm = 0.125;
  HandTracker millimetres(forest_, network_, testing::DefaultHandModel(), camera_, options);
  HandTracker sensor_units(forest_, network_, testing::DefaultHandModel(), eighth, options);
  const TrackedFrame& a = millimetres.TrackWithKeypoints(frames_[0], 1, TrueKeypoints(0));
  ASSERT_TRUE(a.hand_found) << a.note;
  const std::vector<IkTarget> targets = a.targets;
  const PoseCoefficients pose = a.record.coefficients;
  const TrackedFrame& b = sensor_units.TrackWithKeypoints(frames_[0], 1, TrueKeypoints(0));
  ASSERT_TRUE(b.hand_found) << b.note;
  ASSERT_EQ(b.targets.size(), targets.size());
  for (std::size_t k = 0; k < targets.size(); ++k) {
    EXPECT_EQ(b.targets[k].has_depth, targets[k].has_depth) << k;
    EXPECT_DOUBLE_EQ(b.targets[k].uvd.z(), targets[k].uvd.z()) << k;
  }
  EXPECT_EQ(b.record.coefficients, pose);
}

TEST_F(HandTrackerTest, TargetDepthsAddEachKeypointsRadiusAtTheHandsScaleWhenAsked) {
  HandTrackerOptions skin = SmallOptions();
  skin.estimate_scale = false;
  skin.scale = 1.2;
  skin.depth_lookup.surface_offset_mm = 0;
  skin.depth_lookup.radius_offset_factor = 0;  // the default is 1
  HandTrackerOptions behind = skin;
  behind.depth_lookup.radius_offset_factor = 0.5;
  const HandModel& model = testing::DefaultHandModel();
  HandTracker at_skin(forest_, network_, model, camera_, skin);
  HandTracker at_joint(forest_, network_, model, camera_, behind);
  const std::vector<IkTarget> skin_targets = at_skin.TrackWithKeypoints(frames_[0], 1, TrueKeypoints(0)).targets;
  const std::vector<IkTarget>& joint_targets = at_joint.TrackWithKeypoints(frames_[0], 1, TrueKeypoints(0)).targets;
  ASSERT_EQ(skin_targets.size(), joint_targets.size());
  int with_depth = 0;
  for (std::size_t i = 0; i < joint_targets.size(); ++i) {
    ASSERT_EQ(skin_targets[i].has_depth, joint_targets[i].has_depth);
    if (!joint_targets[i].has_depth) continue;
    ++with_depth;
    const double radius_mm = model.keypoints()[static_cast<std::size_t>(joint_targets[i].keypoint)].radius_mm;
    EXPECT_NEAR(joint_targets[i].uvd.z() - skin_targets[i].uvd.z(), 0.5 * 1.2 * radius_mm, 1e-9) << "target " << i;
  }
  EXPECT_GE(with_depth, 10) << "the hand's keypoints find its depth";
}

TEST_F(HandTrackerTest, TheDepthRefinementPullsTheFitOntoTheSurface) {
  const HandModel& model = testing::DefaultHandModel();
  const std::vector<int> evaluation = NyuEvaluationKeypoints(model);
  const auto mean_error_mm = [&](const HandTrackerOptions& options, bool& timed) {
    HandTracker tracker(forest_, network_, model, camera_, options);
    double sum = 0;
    for (std::size_t f = 0; f < frames_.size(); ++f) {
      const std::vector<Eigen::Vector3d> positions = model.KeypointPositions(HandPose(4.0 * static_cast<double>(f)), 1.0);
      const TrackedFrame& result = tracker.TrackWithKeypoints(frames_[f], static_cast<int>(f) + 1, TrueKeypoints(f));
      EXPECT_TRUE(result.hand_found) << result.note;
      for (std::size_t k = 0; k < evaluation.size(); ++k) {
        sum += (UvdToXyz(camera_, result.record.keypoints[k].uvd) - positions[static_cast<std::size_t>(evaluation[k])]).norm();
      }
      for (const auto& [stage, ms] : result.record.timings_ms) timed = timed || stage == "refine";
    }
    return sum / static_cast<double>(14 * frames_.size());
  };
  HandTrackerOptions options = SmallOptions();
  options.estimate_scale = false;
  options.ik.swarm_size = 16;
  options.ik.generations = 20;
  HandTrackerOptions without = options;
  without.refine.point_weight = 0;
  bool timed = false;
  const double keypoints_only = mean_error_mm(without, timed);
  EXPECT_FALSE(timed) << "off at point weight 0";
  const double refined = mean_error_mm(options, timed);
  EXPECT_TRUE(timed) << "on by default";
  // The keypoints' depth is guessed from the skin's; the surface says more. Measured: 5.07 mm without,
  // 4.12 mm with (frames of half the NYU camera's resolution).
  EXPECT_LT(refined, 0.9 * keypoints_only) << "without " << keypoints_only;
}

TEST_F(HandTrackerTest, AFitThatContradictsItsTargetsCoastsOnTheLastGoodFit) {
  HandTrackerOptions options = SmallOptions();
  options.estimate_scale = false;
  options.refine.point_weight = 0;  // the coasting alone
  options.coast_residual_mm = 0;
  // Frame 3's keypoints in reverse order: no hand matches them all.
  std::vector<KeypointObservation> scrambled = TrueKeypoints(2);
  std::reverse(scrambled.begin(), scrambled.end());
  HandTracker plain(forest_, network_, testing::DefaultHandModel(), camera_, options);
  const double good_residual = plain.TrackWithKeypoints(frames_[0], 1, TrueKeypoints(0)).record.residual_mm;
  plain.TrackWithKeypoints(frames_[1], 2, TrueKeypoints(1));
  const PoseRecord contradicted = plain.TrackWithKeypoints(frames_[2], 3, scrambled).record;
  ASSERT_LT(2 * good_residual, contradicted.residual_mm);

  options.coast_residual_mm = 0.5 * contradicted.residual_mm;
  HandTracker coasting(forest_, network_, testing::DefaultHandModel(), camera_, options);
  coasting.TrackWithKeypoints(frames_[0], 1, TrueKeypoints(0));
  const PoseCoefficients good = coasting.TrackWithKeypoints(frames_[1], 2, TrueKeypoints(1)).record.coefficients;
  const PoseCoefficients coasted = coasting.TrackWithKeypoints(frames_[2], 3, scrambled).record.coefficients;
  // The last good pose, moved as the hand (and so the mask) moved: 4 mm along x.
  EXPECT_EQ(coasted.tail<39>(), good.tail<39>());
  EXPECT_NEAR(coasted[coeff::kPositionX] - good[coeff::kPositionX], 4.0, 1.5);
  EXPECT_NEAR(coasted[coeff::kPositionY], good[coeff::kPositionY], 1.5);
  EXPECT_NEAR(coasted[coeff::kPositionZ], good[coeff::kPositionZ], 1.5);
  EXPECT_NE(coasted, contradicted.coefficients);

  // No frames to coast: the contradicted fit is reported.
  options.coast_frames = 0;
  HandTracker never(forest_, network_, testing::DefaultHandModel(), camera_, options);
  never.TrackWithKeypoints(frames_[0], 1, TrueKeypoints(0));
  never.TrackWithKeypoints(frames_[1], 2, TrueKeypoints(1));
  EXPECT_NE(never.TrackWithKeypoints(frames_[2], 3, scrambled).record.coefficients.tail<39>(), good.tail<39>());
  options.coast_frames = -1;
  EXPECT_THROW(options.Check(), Error);
}

// While tracking, the mask is the blob near the previous frame's hand, not the largest: a larger
// confident blob (an object beside the hand, a forearm seen end-on) appears in frame 2.
TEST_F(HandTrackerTest, WhileTrackingTheMaskStaysOnTheBlobNearThePreviousHand) {
  const cv::Rect hand = cv::boundingRect(frames_[1] > 0);
  ASSERT_GE(hand.x, 70) << "room for the other blob left of the hand";
  cv::Mat with_object = frames_[1].clone();
  with_object(cv::Rect(0, 0, hand.x - 10, camera_.height)).setTo(550);
  const int hand_pixels = cv::countNonZero(frames_[1]);
  ASSERT_GT((hand.x - 10) * camera_.height, hand_pixels) << "the object's blob is the larger";
  const cv::Point inside_hand(hand.x + hand.width / 2, hand.y + hand.height / 2);
  ASSERT_GT(frames_[1].at<std::uint16_t>(inside_hand), 0);

  HandTrackerOptions options = SmallOptions();
  options.estimate_scale = false;
  for (double region_mm : {100.0, 0.0}) {
    options.mask_region_mm = region_mm;
    HandTracker tracker(forest_, network_, testing::DefaultHandModel(), camera_, options);
    ASSERT_TRUE(tracker.TrackWithKeypoints(frames_[0], 1, TrueKeypoints(0)).hand_found);
    const TrackedFrame& second = tracker.TrackWithKeypoints(with_object, 2, TrueKeypoints(1));
    ASSERT_TRUE(second.hand_found) << second.note;
    const bool on_hand = second.mask.at<std::uint8_t>(inside_hand) != 0;
    const bool on_object = second.mask.at<std::uint8_t>(camera_.height / 2, (hand.x - 10) / 2) != 0;
    if (region_mm > 0) {
      EXPECT_TRUE(on_hand && !on_object) << "the hand's blob, within 100 mm of frame 1's";
      EXPECT_NEAR(cv::countNonZero(second.mask), hand_pixels, 0.02 * hand_pixels);
    } else {
      EXPECT_TRUE(on_object && !on_hand) << "the largest blob";
    }
  }
  options.mask_region_mm = -1;
  EXPECT_THROW(options.Check(), Error);
}

// With the refinement on, a coasted pose follows the depth pixels as a rigid body: the hand turned
// while its keypoints were scrambled, and the held articulation turns with it.
TEST_F(HandTrackerTest, ACoastedPoseFollowsTheDepthAsARigidBody) {
  const HandModel& model = testing::DefaultHandModel();
  PoseCoefficients turned = HandPose(8.0);
  turned[coeff::kOrientationY] += 0.3;
  cv::Mat turned_frame;
  renderer_.Render(turned, 1.0, camera_).convertTo(turned_frame, CV_16UC1);
  std::vector<KeypointObservation> scrambled = TrueKeypoints(2);
  std::reverse(scrambled.begin(), scrambled.end());

  HandTrackerOptions options = SmallOptions();
  options.estimate_scale = false;
  const auto coast_on_turned_frame = [&](bool follow_depth) {
    options.coast_follow_depth = follow_depth;
    HandTracker tracker(forest_, network_, model, camera_, options);
    tracker.TrackWithKeypoints(frames_[0], 1, TrueKeypoints(0));
    const PoseCoefficients good = tracker.TrackWithKeypoints(frames_[1], 2, TrueKeypoints(1)).record.coefficients;
    const PoseCoefficients coasted = tracker.TrackWithKeypoints(turned_frame, 3, scrambled).record.coefficients;
    EXPECT_EQ(coasted.tail<36>(), good.tail<36>()) << "the articulation is held";
    return coasted;
  };
  options.coast_residual_mm = 15;  // between the good fits' residual and the scrambled frame's
  const double moved_error = KeypointErrorMm(coast_on_turned_frame(false), turned);
  const double followed_error = KeypointErrorMm(coast_on_turned_frame(true), turned);
  EXPECT_GT(moved_error, 10) << "followed " << followed_error;
  // Measured: 12.7 mm moved, 8.2 mm followed (the scrambled targets still pull).
  EXPECT_LT(followed_error, 0.75 * moved_error) << "moved " << moved_error << " mm, followed " << followed_error;
}

// A fit far from its 3D targets is as often a good fit to wrong targets as a bad fit: with
// coast_surface_check (the default) it coasts only where the held pose explains the depth pixels and
// silhouette better. Frame 3's fingers curl: the held pose, straight-fingered, cannot explain them.
TEST_F(HandTrackerTest, CoastingNeedsAHeldPoseThatExplainsTheSurfaceBetter) {
  PoseCoefficients curled = HandPose(8.0);
  for (int f = 0; f < coeff::kFingerCount; ++f) {
    curled[coeff::FingerTheta(f)] = -0.5;
    curled[coeff::FingerKnuckleMid(f)] = -0.6;
    curled[coeff::FingerKnuckleEnd(f)] = -0.6;
  }
  cv::Mat curled_frame;
  renderer_.Render(curled, 1.0, camera_).convertTo(curled_frame, CV_16UC1);
  HandTrackerOptions options = SmallOptions();
  options.estimate_scale = false;
  options.ik.swarm_size = 16;
  options.ik.generations = 20;
  const auto third_frame = [&](double coast_bar, bool check, double& good_residual) {
    options.coast_residual_mm = coast_bar;
    options.coast_surface_check = check;
    HandTracker tracker(forest_, network_, testing::DefaultHandModel(), camera_, options);
    const double first = tracker.TrackWithKeypoints(frames_[0], 1, TrueKeypoints(0)).record.residual_mm;
    good_residual = std::max(first, tracker.TrackWithKeypoints(frames_[1], 2, TrueKeypoints(1)).record.residual_mm);
    return tracker.TrackWithKeypoints(curled_frame, 3, KeypointsOf(curled)).record;
  };
  double good_residual = 0;
  const PoseRecord fit = third_frame(0, false, good_residual);  // never coasts
  // Measured: 4.0 mm for the straight hands, 25.5 for the curled one (its fingertips are hidden).
  ASSERT_LT(2 * good_residual, fit.residual_mm);
  const double bar = 0.5 * (good_residual + fit.residual_mm);
  const PoseRecord checked = third_frame(bar, true, good_residual);
  EXPECT_EQ(checked.coefficients, fit.coefficients) << "the fit explains the curled fingers; it is reported";
  const PoseRecord unchecked = third_frame(bar, false, good_residual);
  EXPECT_NE(unchecked.coefficients, fit.coefficients) << "without the check, the held pose";
  // Measured: 14.2 mm from the fit (the fingers curl by 0.5-0.6 rad in one frame), 19.7 held.
  EXPECT_LT(KeypointErrorMm(checked.coefficients, curled), 0.85 * KeypointErrorMm(unchecked.coefficients, curled));
}

TEST_F(HandTrackerTest, AFitFarFromItsDepthTargetsIsNotTheNextStart) {
  HandTrackerOptions options = SmallOptions();
  options.estimate_scale = false;
  HandTracker cold(forest_, network_, testing::DefaultHandModel(), camera_, options);
  const PoseCoefficients cold_second = cold.TrackWithKeypoints(frames_[1], 2, TrueKeypoints(1)).record.coefficients;
  // With a 3D bar no fit can pass, frame 2 starts cold whatever frame 1 gave ...
  options.restart_residual_mm = 1e-6;
  HandTracker strict(forest_, network_, testing::DefaultHandModel(), camera_, options);
  ASSERT_TRUE(strict.TrackWithKeypoints(frames_[0], 1, TrueKeypoints(0)).hand_found);
  EXPECT_EQ(strict.TrackWithKeypoints(frames_[1], 2, TrueKeypoints(1)).record.coefficients, cold_second);
  // ... while with the default bar frame 1's fit is frame 2's start.
  options.restart_residual_mm = HandTrackerOptions().restart_residual_mm;
  HandTracker warm(forest_, network_, testing::DefaultHandModel(), camera_, options);
  const TrackedFrame& first = warm.TrackWithKeypoints(frames_[0], 1, TrueKeypoints(0));
  ASSERT_LT(first.record.residual_mm, options.restart_residual_mm);
  EXPECT_NE(warm.TrackWithKeypoints(frames_[1], 2, TrueKeypoints(1)).record.coefficients, cold_second);
  options.restart_residual_mm = 0;
  EXPECT_THROW(options.Check(), Error);
}

TEST_F(HandTrackerTest, FixesTheScaleAfterItsFramesAndGivesTheSamePosesForAnyThreadCount) {
  std::vector<std::vector<PoseRecord>> runs;
  for (int threads : {1, 2}) {
    HandTrackerOptions options = SmallOptions();
    options.forest.parallel.num_threads = threads;
    options.convnet.parallel.num_threads = threads;
    options.ik.parallel.num_threads = threads;
    HandTracker tracker(forest_, network_, testing::DefaultHandModel(), camera_, options);
    std::vector<PoseRecord> records;
    for (std::size_t f = 0; f < frames_.size(); ++f) {
      const TrackedFrame& result = tracker.Track(frames_[f], static_cast<int>(f) + 1);
      ASSERT_TRUE(result.hand_found) << result.note;
      records.push_back(result.record);
      EXPECT_EQ(tracker.scale_fixed(), f + 1 >= 2) << "frame " << f + 1;
    }
    EXPECT_GT(tracker.scale(), 0.5);
    runs.push_back(records);
  }
  for (std::size_t f = 0; f < frames_.size(); ++f) {
    EXPECT_EQ(runs[0][f].coefficients, runs[1][f].coefficients) << "frame " << f + 1;
  }
}

// The scale from the depth (the default): a hand 10 % larger than the model, given its true image
// keypoints, is measured within 3 % over the first frames; the scale in use moves with each frame's
// fit and is fixed after scale_frames.
TEST_F(HandTrackerTest, MeasuresTheHandsScaleFromItsDepth) {
  constexpr double kTrueScale = 1.1;
  HandTrackerOptions options = SmallOptions();
  options.scale_frames = 3;
  ASSERT_TRUE(options.scale_from_depth);
  HandTracker tracker(forest_, network_, testing::DefaultHandModel(), camera_, options);
  for (std::size_t f = 0; f < 3; ++f) {
    cv::Mat depth;
    renderer_.Render(HandPose(4.0 * static_cast<double>(f)), kTrueScale, camera_).convertTo(depth, CV_16UC1);
    const TrackedFrame& result = tracker.TrackWithKeypoints(depth, static_cast<int>(f) + 1, TrueKeypoints(f, kTrueScale));
    ASSERT_TRUE(result.hand_found) << result.note;
    EXPECT_EQ(tracker.scale_fixed(), f == 2) << "frame " << f + 1;
    EXPECT_NE(tracker.scale(), 1.0) << "frame " << f + 1;
  }
  EXPECT_NEAR(tracker.scale(), kTrueScale, 0.03 * kTrueScale);  // measured: 1.094

  options.scale_fit_rounds = 0;
  EXPECT_THROW(options.Check(), Error);
}

// The thickness from the depth (estimate_thickness, the default): a hand whose surface is 4 mm thicker
// than the model's (ThickenHandMesh), given its true image keypoints, is measured within 1.5 mm beside
// its scale; each record carries the scale and thickness its pose is of. With estimate_thickness off
// the given thickness stays.
TEST_F(HandTrackerTest, MeasuresTheHandsThicknessFromItsDepth) {
  constexpr double kTrueThickness = 4;
  const HandModel thick = ThickenHandMesh(testing::DefaultHandModel(), kTrueThickness);
  DepthRenderer thick_renderer(context_, thick, HiddenForearm());
  HandTrackerOptions options = SmallOptions();
  options.scale_frames = 3;
  ASSERT_TRUE(options.estimate_thickness);
  HandTracker tracker(forest_, network_, testing::DefaultHandModel(), camera_, options);
  HandTrackerOptions fixed_options = options;
  fixed_options.estimate_thickness = false;
  fixed_options.thickness_mm = 1.5;
  HandTracker fixed(forest_, network_, testing::DefaultHandModel(), camera_, fixed_options);
  for (std::size_t f = 0; f < 3; ++f) {
    cv::Mat depth;
    thick_renderer.Render(HandPose(4.0 * static_cast<double>(f)), 1.0, camera_).convertTo(depth, CV_16UC1);
    const TrackedFrame& result = tracker.TrackWithKeypoints(depth, static_cast<int>(f) + 1, TrueKeypoints(f));
    ASSERT_TRUE(result.hand_found) << result.note;
    EXPECT_EQ(result.record.thickness_mm, tracker.thickness_mm()) << "frame " << f + 1;
    EXPECT_EQ(result.record.scale, tracker.scale()) << "frame " << f + 1;
    EXPECT_EQ(fixed.TrackWithKeypoints(depth, static_cast<int>(f) + 1, TrueKeypoints(f)).record.thickness_mm, 1.5);
  }
  EXPECT_NEAR(tracker.thickness_mm(), kTrueThickness, 1.5);  // measured: 2.62
  EXPECT_NEAR(tracker.scale(), 1.0, 0.03);
  EXPECT_EQ(fixed.thickness_mm(), 1.5);

  options.thickness_mm = 10;
  EXPECT_THROW(options.Check(), Error);
}

// new_user_after_frames: after that many frames without a hand the next hand's scale is estimated
// anew (another user, 10 % larger, here); without it the first user's scale stays.
TEST_F(HandTrackerTest, AHandAfterLongWithoutOneStartsANewShapeEstimate) {
  constexpr double kNewScale = 1.1;
  HandTrackerOptions options = SmallOptions();
  options.estimate_thickness = false;
  options.new_user_after_frames = 2;
  HandTrackerOptions never = options;
  never.new_user_after_frames = 0;
  HandTracker tracker(forest_, network_, testing::DefaultHandModel(), camera_, options);
  HandTracker keeps(forest_, network_, testing::DefaultHandModel(), camera_, never);
  const cv::Mat empty = cv::Mat::zeros(frames_[0].size(), CV_16UC1);
  int frame = 0;
  for (HandTracker* t : {&tracker, &keeps}) {
    frame = 0;
    for (std::size_t f = 0; f < 2; ++f) ASSERT_TRUE(t->TrackWithKeypoints(frames_[f], ++frame, TrueKeypoints(f)).hand_found);
    ASSERT_TRUE(t->scale_fixed());
    // One frame without a hand is not enough; two are.
    EXPECT_FALSE(t->Track(empty, ++frame).hand_found);
    ASSERT_TRUE(t->TrackWithKeypoints(frames_[0], ++frame, TrueKeypoints(0)).hand_found);
    EXPECT_TRUE(t->scale_fixed());
    EXPECT_FALSE(t->Track(empty, ++frame).hand_found);
    EXPECT_FALSE(t->Track(empty, ++frame).hand_found);
  }
  const double first_scale = keeps.scale();
  EXPECT_NEAR(tracker.scale(), first_scale, 1e-12);
  for (std::size_t f = 0; f < 2; ++f) {
    cv::Mat depth;
    renderer_.Render(HandPose(4.0 * static_cast<double>(f)), kNewScale, camera_).convertTo(depth, CV_16UC1);
    ASSERT_TRUE(tracker.TrackWithKeypoints(depth, frame + 1, TrueKeypoints(f, kNewScale)).hand_found);
    ASSERT_TRUE(keeps.TrackWithKeypoints(depth, frame + 1, TrueKeypoints(f, kNewScale)).hand_found);
    ++frame;
    EXPECT_EQ(tracker.scale_fixed(), f == 1) << "the new estimate's frame " << f + 1;
  }
  EXPECT_NEAR(tracker.scale(), kNewScale, 0.03 * kNewScale);
  EXPECT_EQ(keeps.scale(), first_scale);
  EXPECT_NEAR(first_scale, 1.0, 0.03);

  options.new_user_after_frames = -1;
  EXPECT_THROW(options.Check(), Error);
}

// recenter_while_tracking: on a warm frame the kept crop is centred on the peaks of a first pass
// whose crop is the one tracking alone would use (the previous pose's keypoint mean).
TEST_F(HandTrackerTest, WhileTrackingTheCropIsCentredOnTheFirstPassesPeaks) {
  const ConvNetModel blob = FixedBlobNetwork();  // every keypoint at one place of its crop
  HandTrackerOptions options = SmallOptions();
  options.restart_residual_px = 1e9;  // the blob's keypoints fit no hand: keep tracking anyway
  options.restart_residual_mm = 1e9;
  options.coast_residual_mm = 0;
  const auto second_frame = [&](bool recenter_while_tracking, TrackedFrame& kept) {
    options.recenter_while_tracking = recenter_while_tracking;
    HandTracker tracker(forest_, blob, testing::DefaultHandModel(), camera_, options);
    ASSERT_TRUE(tracker.Track(frames_[0], 1).hand_found);
    kept = tracker.Track(frames_[1], 2);
    ASSERT_TRUE(kept.hand_found) << kept.note;
  };
  TrackedFrame one_pass, two_passes;
  second_frame(false, one_pass);
  second_frame(true, two_passes);
  // Without the option the kept crop is the first pass's; its peak, in the image, is the second
  // pass's centre.
  const int size = blob.architecture.heatmap_size;
  const Eigen::Vector2d peak = one_pass.crop.GridToImage(one_pass.peaks[0].uv, size);
  EXPECT_NEAR(two_passes.crop.center_u, peak.x(), 1e-6);
  EXPECT_NEAR(two_passes.crop.center_v, peak.y(), 1e-6);
  EXPECT_EQ(two_passes.crop.center_depth_mm, one_pass.crop.center_depth_mm);
  EXPECT_GT(std::hypot(two_passes.crop.center_u - one_pass.crop.center_u,
                       two_passes.crop.center_v - one_pass.crop.center_v), 1.0);
}

// Left hands: the frames of the fixture seen in a mirror, the left hand posed by the mirrored poses.
class LeftHandTrackerTest : public HandTrackerTest {
 protected:
  LeftHandTrackerTest() : left_model_(MirrorHandModel(testing::DefaultHandModel())) {
    DepthRenderer left_renderer(context_, left_model_, HiddenForearm());
    for (double x : {0.0, 4.0, 8.0}) {
      cv::Mat depth;
      left_renderer.Render(MirrorPoseCoefficients(HandPose(x)), 1.0, camera_).convertTo(depth, CV_16UC1);
      left_frames_.push_back(depth);
    }
  }
  // The true image positions of the left hand's 14 evaluation keypoints in frame f (0-based).
  std::vector<KeypointObservation> TrueLeftKeypoints(std::size_t f) const {
    const std::vector<int> evaluation = NyuEvaluationKeypoints(left_model_);
    const std::vector<Eigen::Vector3d> positions =
        left_model_.KeypointPositions(MirrorPoseCoefficients(HandPose(4.0 * static_cast<double>(f))), 1.0);
    std::vector<KeypointObservation> given(evaluation.size());
    for (std::size_t k = 0; k < evaluation.size(); ++k) {
      given[k].uv = XyzToUvd(camera_, positions[static_cast<std::size_t>(evaluation[k])]).head<2>();
    }
    return given;
  }

  const HandModel left_model_;
  std::vector<cv::Mat> left_frames_;
};

TEST_F(LeftHandTrackerTest, TheNetworkSeesALeftHandsCropMirroredAndItsHeatMapsAreMirroredBack) {
  HandTrackerOptions options = SmallOptions();
  options.recenter_crop = false;
  const ConvNetModel blob = FixedBlobNetwork();  // every heat map peaks at grid (1.4, 1.7)
  HandTracker right(forest_, blob, testing::DefaultHandModel(), camera_, options);
  HandTracker left(forest_, blob, left_model_, camera_, options);
  const int size = blob.architecture.heatmap_size;
  const TrackedFrame& a = right.Track(frames_[0], 1);
  ASSERT_EQ(a.peaks.size(), 14u);
  EXPECT_NEAR(a.peaks[0].uv.x(), 1.4, 0.05);
  const TrackedFrame& b = left.Track(frames_[0], 1);
  ASSERT_EQ(b.peaks.size(), 14u);
  for (const HeatmapPeak& peak : b.peaks) {
    EXPECT_NEAR(peak.uv.x(), size - 1 - 1.4, 0.05) << "mirrored about the crop's centre";
    EXPECT_NEAR(peak.uv.y(), 1.7, 0.05);
  }
  ASSERT_TRUE(b.hand_found) << b.note;
  EXPECT_EQ(b.record.side, HandSide::kLeft);
  EXPECT_EQ(a.record.side, HandSide::kRight);
  EXPECT_NE(PoseRecordToJsonLine(b.record).find("\"side\":\"left\""), std::string::npos);
}

TEST_F(LeftHandTrackerTest, FitsALeftHandWithTheMirroredModelWhereTheRightOneCannot) {
  HandTrackerOptions options = SmallOptions();
  options.estimate_scale = false;
  options.ik.swarm_size = 16;
  options.ik.generations = 20;
  HandTracker left(forest_, network_, left_model_, camera_, options);
  HandTracker right(forest_, network_, testing::DefaultHandModel(), camera_, options);
  for (std::size_t f = 0; f < left_frames_.size(); ++f) {
    const std::vector<KeypointObservation> given = TrueLeftKeypoints(f);
    const int frame = static_cast<int>(f) + 1;
    const TrackedFrame& fit = left.TrackWithKeypoints(left_frames_[f], frame, given);
    ASSERT_TRUE(fit.hand_found) << fit.note;
    const std::vector<Eigen::Vector3d> truth =
        left_model_.KeypointPositions(MirrorPoseCoefficients(HandPose(4.0 * static_cast<double>(f))), 1.0);
    const std::vector<int> evaluation = NyuEvaluationKeypoints(left_model_);
    double error_mm = 0;
    for (std::size_t k = 0; k < evaluation.size(); ++k) {
      error_mm += (fit.record.keypoints[k].xyz - truth[static_cast<std::size_t>(evaluation[k])]).norm() / 14;
    }
    EXPECT_LT(error_mm, 8.0) << "frame " << frame << ", as a right hand's fit to its own keypoints";
    const double left_residual = fit.record.residual_px;
    const TrackedFrame& wrong = right.TrackWithKeypoints(left_frames_[f], frame, given);
    ASSERT_TRUE(wrong.hand_found) << wrong.note;
    EXPECT_GT(wrong.record.residual_px, 2 * left_residual + 1) << "frame " << frame;
  }
}

TEST_F(LeftHandTrackerTest, ASideDecidingTrackerKeepsTheSideWhoseFitsLieNearerAndDecidesANewTrackAnew) {
  HandTrackerOptions options = SmallOptions();
  options.estimate_scale = false;
  SideDecisionOptions decision;
  decision.frames = 2;
  decision.new_track_after_frames = 2;
  const std::array<const ConvNetModel*, 1> networks = {&network_};
  SideDecidingTracker tracker(forest_, networks, testing::DefaultHandModel(), camera_, options, decision);
  EXPECT_FALSE(tracker.decided());
  for (std::size_t f = 0; f < 3; ++f) {
    const TrackedFrame& out = tracker.TrackWithKeypoints(left_frames_[f], static_cast<int>(f) + 1, TrueLeftKeypoints(f));
    ASSERT_TRUE(out.hand_found) << out.note;
    EXPECT_EQ(out.record.side, HandSide::kLeft) << "frame " << f + 1;
    EXPECT_EQ(tracker.decided(), f >= 1) << "decided over 2 frames";
  }
  EXPECT_EQ(tracker.side(), HandSide::kLeft);
  EXPECT_EQ(tracker.model().side(), HandSide::kLeft);
  // Two frames without a hand end the track; a right hand then takes the next one.
  const cv::Mat empty(camera_.height, camera_.width, CV_16UC1, cv::Scalar(0));
  EXPECT_FALSE(tracker.Track(empty, 4).hand_found);
  EXPECT_TRUE(tracker.decided());
  EXPECT_FALSE(tracker.Track(empty, 5).hand_found);
  EXPECT_FALSE(tracker.decided());
  for (std::size_t f = 0; f < 2; ++f) {
    const TrackedFrame& out = tracker.TrackWithKeypoints(frames_[f], static_cast<int>(f) + 6, TrueKeypoints(f));
    ASSERT_TRUE(out.hand_found) << out.note;
    EXPECT_EQ(out.record.side, HandSide::kRight);
  }
  EXPECT_TRUE(tracker.decided());
  EXPECT_EQ(tracker.side(), HandSide::kRight);
  decision.frames = 0;
  EXPECT_THROW(SideDecidingTracker(forest_, networks, testing::DefaultHandModel(), camera_, options, decision), Error);
}

// Two hands apart in one frame: a right hand left of the image's centre and a left hand, its mirror
// image, right of it, moving 4 mm a frame towards each other; either may be left out.
class TwoHandTrackerTest : public LeftHandTrackerTest {
 protected:
  cv::Mat TwoHands(int f, bool right_hand = true, bool left_hand = true) {
    DepthRenderer left_renderer(context_, left_model_, HiddenForearm());
    const PoseCoefficients pose = HandPose(-100.0 + 4.0 * f);
    cv::Mat right = renderer_.Render(pose, 1.0, camera_);
    cv::Mat left = left_renderer.Render(MirrorPoseCoefficients(pose), 1.0, camera_);
    if (!right_hand) right.setTo(0);
    if (!left_hand) left.setTo(0);
    cv::Mat both = right + left;  // the hands do not overlap
    cv::Mat depth;
    both.convertTo(depth, CV_16UC1);
    return depth;
  }
  // The image column of a hand's centre.
  static double CentreU(const TrackedHand& hand) { return hand.frame->hand_center.x(); }
};

TEST_F(TwoHandTrackerTest, FollowsEachHandWithItsOwnIdAndGivesAReturningHandANewOne) {
  HandTrackerOptions options = SmallOptions();
  options.recenter_crop = false;
  MultiHandOptions multi;
  multi.end_after_frames = 2;
  const std::array<const ConvNetModel*, 1> networks = {&network_};
  MultiHandTracker tracker(forest_, networks, testing::DefaultHandModel(), camera_, options, multi);
  // A new hand a frame: the first frame finds one, the second both.
  const std::vector<TrackedHand>& first = tracker.Track(TwoHands(0), 1);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].id, 1);
  const bool first_is_on_the_left = CentreU(first[0]) < camera_.cx;
  for (int f = 1; f < 4; ++f) {
    const std::vector<TrackedHand>& hands = tracker.Track(TwoHands(f), f + 1);
    ASSERT_EQ(hands.size(), 2u) << "frame " << f + 1;
    EXPECT_EQ(hands[0].id, 1);
    EXPECT_EQ(hands[1].id, 2);
    EXPECT_EQ(hands[0].frame->record.hand, 1) << "the records carry the ids";
    EXPECT_EQ(hands[1].frame->record.hand, 2);
    EXPECT_EQ(CentreU(hands[0]) < camera_.cx, first_is_on_the_left) << "hand 1 stays the hand it was";
    EXPECT_NE(CentreU(hands[1]) < camera_.cx, first_is_on_the_left);
    EXPECT_EQ(cv::countNonZero(hands[0].frame->mask & hands[1].frame->mask), 0) << "each hand its own blob";
    EXPECT_GT(cv::countNonZero(hands[0].frame->mask), 200);
    EXPECT_GT(cv::countNonZero(hands[1].frame->mask), 200);
  }
  // Hand 1 leaves for two frames: its track ends, and hand 2 keeps its id and its hand.
  const bool keep_right = !first_is_on_the_left;
  for (int f = 4; f < 6; ++f) {
    const std::vector<TrackedHand>& hands = tracker.Track(TwoHands(f, keep_right, !keep_right), f + 1);
    ASSERT_EQ(hands.size(), 1u) << "frame " << f + 1 << ": hand 2 is not taken for hand 1";
    EXPECT_EQ(hands[0].id, 2);
  }
  const std::vector<TrackedHand>& back = tracker.Track(TwoHands(6), 7);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].id, 2);
  EXPECT_EQ(back[1].id, 3) << "a hand that comes back is a new track";
  EXPECT_EQ(CentreU(back[1]) < camera_.cx, first_is_on_the_left);
  EXPECT_THROW(tracker.TrackerOf(1), Error);
  EXPECT_NO_THROW(tracker.TrackerOf(3));
}

TEST_F(TwoHandTrackerTest, OneHandIsTrackedAsByAOneHandTracker) {
  HandTrackerOptions options = SmallOptions();
  MultiHandOptions multi;
  multi.max_hands = 1;
  const std::array<const ConvNetModel*, 1> networks = {&network_};
  MultiHandTracker multiple(forest_, networks, testing::DefaultHandModel(), camera_, options, multi);
  HandTracker single(forest_, networks, testing::DefaultHandModel(), camera_, options);
  for (std::size_t f = 0; f < frames_.size(); ++f) {
    const std::vector<TrackedHand>& hands = multiple.Track(frames_[f], static_cast<int>(f) + 1);
    const TrackedFrame& alone = single.Track(frames_[f], static_cast<int>(f) + 1);
    ASSERT_TRUE(alone.hand_found) << alone.note;
    ASSERT_EQ(hands.size(), 1u);
    EXPECT_EQ(hands[0].frame->record.coefficients, alone.record.coefficients) << "frame " << f + 1;
  }
  multi.max_hands = 0;
  EXPECT_THROW(MultiHandTracker(forest_, networks, testing::DefaultHandModel(), camera_, options, multi), Error);
}

}  // namespace
}  // namespace handpose
