#include "handpose/fit/fit_frame.h"

#include <gtest/gtest.h>

#include "fit_test_scene.h"
#include "handpose/core/error.h"
#include "testing/libhand_model.h"

namespace handpose {
namespace {

double MeanKeypointError(const HandModel& model, const PoseCoefficients& a, const PoseCoefficients& b) {
  const std::vector<Eigen::Vector3d> ka = model.KeypointPositions(a), kb = model.KeypointPositions(b);
  double sum = 0;
  for (std::size_t k = 0; k < ka.size(); ++k) sum += (ka[k] - kb[k]).norm();
  return sum / static_cast<double>(ka.size());
}

Camera CameraWith(const CameraIntrinsics& intrinsics) {
  Camera camera;
  camera.intrinsics = intrinsics;
  return camera;
}

// The test hand rendered by one camera at half NYU resolution, and the objective of fitting the
// model to that frame.
struct RenderedFitScene {
  explicit RenderedFitScene(const PoseCoefficients& pose = testing::TestHandPose())
      : renderer(context, model, testing::HandOnlyRendererOptions()),
        truth(pose),
        frame(testing::RenderFrame(renderer, truth, intrinsics)),
        objective(context, model, {CameraWith(intrinsics)}) {
    objective.SetFrame({frame.depth}, {frame.mask});
  }
  const HandModel& model = testing::DefaultHandModel();
  const EglContext context;
  DepthRenderer renderer;
  const CameraIntrinsics intrinsics = testing::HalfNyuCamera();
  const PoseCoefficients truth;
  const testing::RenderedFrame frame;
  FitObjective objective;
};

// pose with each of fingers bent far down at its root: beyond the full swarm's radii (a tenth of
// the range), where only a restart or a guess brings it back.
PoseCoefficients WithFingersBentDown(PoseCoefficients pose, std::initializer_list<int> fingers) {
  for (int finger : fingers) {
    pose[coeff::FingerRootTheta(finger)] += 0.9;
    pose[coeff::FingerTheta(finger)] += 0.6;
  }
  return pose;
}

// A short fit (no global stage, no polish) that leaves a far finger where it is.
FitFrameOptions ShortFingerFitOptions() {
  FitFrameOptions options;
  options.global_generations = 0;
  options.swarm.max_generations = 8;
  options.simplex.max_evaluations = 0;
  return options;
}

TEST(FitFrame, RecoversARenderedPoseFromAPerturbedStart) {
  RenderedFitScene scene;
  const HandModel& model = scene.model;
  const PoseCoefficients& truth = scene.truth;
  FitObjective& objective = scene.objective;

  PoseCoefficients start = truth;
  start[coeff::kPositionX] += 12;
  start[coeff::kPositionZ] -= 15;
  start[coeff::kOrientationY] += 0.15;
  start[coeff::FingerKnuckleMid(0)] += 0.5;
  start[coeff::FingerRootTheta(3)] -= 0.2;
  start[coeff::kThumbPhi] -= 0.3;
  const double start_error = MeanKeypointError(model, start, truth);
  ASSERT_GT(start_error, 10);

  FitFrameOptions options;
  options.swarm.max_generations = 50;
  options.simplex.max_evaluations = 600;
  const FitFrameResult result = FitFrame(objective, start, options);
  const double error = MeanKeypointError(model, result.pose, truth);
  EXPECT_LT(error, 4.0) << "start error " << start_error << " mm";
  EXPECT_LE(result.terms.total, result.swarm_value + 1e-9);
  EXPECT_LT(result.terms.total, objective.EvaluateTerms(start).total);
  EXPECT_GT(result.evaluations, 50 * 64);

  // The same seed gives the same fit.
  options.swarm.max_generations = 3;
  options.simplex.max_evaluations = 100;
  EXPECT_EQ(FitFrame(objective, start, options).pose, FitFrame(objective, start, options).pose);
}

TEST(FitFrame, FingerRestartsBringBackAFingerFarFromItsStart) {
  RenderedFitScene scene;
  const HandModel& model = scene.model;
  const PoseCoefficients& truth = scene.truth;
  FitObjective& objective = scene.objective;
  const PoseCoefficients start = WithFingersBentDown(truth, {3});  // the index finger
  FitFrameOptions options = ShortFingerFitOptions();
  const FitFrameResult without = FitFrame(objective, start, options);
  options.finger_generations = 8;
  const FitFrameResult with = FitFrame(objective, start, options);
  EXPECT_GE(with.fingers_moved, 1);
  EXPECT_LT(with.terms.total, without.terms.total);
  const auto index_error = [&](const PoseCoefficients& pose) {
    return std::abs(pose[coeff::FingerRootTheta(3)] - truth[coeff::FingerRootTheta(3)]);
  };
  EXPECT_LT(index_error(with.pose), 0.5 * index_error(without.pose))
      << "index root angle error " << index_error(with.pose) << " against " << index_error(without.pose);
  EXPECT_LT(MeanKeypointError(model, with.pose, truth), MeanKeypointError(model, without.pose, truth));
}

TEST(FitFrame, BestFirstFingerRestartsBringBackTwoLostFingersOneAfterTheOther) {
  RenderedFitScene scene;
  const HandModel& model = scene.model;
  const PoseCoefficients& truth = scene.truth;
  FitObjective& objective = scene.objective;
  const PoseCoefficients start = WithFingersBentDown(truth, {0, 3});  // the little and the index finger
  FitFrameOptions options = ShortFingerFitOptions();
  const FitFrameResult without = FitFrame(objective, start, options);
  options.finger_generations = 8;
  options.finger_best_first = true;
  const FitFrameResult with = FitFrame(objective, start, options);
  // One finger a round: the second comes back in the round after the first.
  EXPECT_GE(with.fingers_moved, 2);
  EXPECT_LT(with.terms.total, without.terms.total);
  for (int finger : {0, 3}) {
    const int root = coeff::FingerRootTheta(finger);
    EXPECT_LT(std::abs(with.pose[root] - truth[root]), 0.5 * std::abs(without.pose[root] - truth[root])) << "finger " << finger;
  }
  EXPECT_LT(MeanKeypointError(model, with.pose, truth), MeanKeypointError(model, without.pose, truth));
  EXPECT_EQ(FitFrame(objective, start, options).pose, with.pose);
}

TEST(FitFrame, AGoodGuessOfTheFingersIsTakenAndABadOneCostsNothing) {
  RenderedFitScene scene;
  const HandModel& model = scene.model;
  const PoseCoefficients& truth = scene.truth;
  FitObjective& objective = scene.objective;
  // The start lags behind the hand: the index finger far from its place, the hand shifted.
  PoseCoefficients start = WithFingersBentDown(truth, {3});
  start[coeff::kPositionX] += 10;
  // The guess has the fingers right but the position as far off as the start's.
  PoseCoefficients guess = truth;
  guess[coeff::kPositionX] += 10;
  const PoseCoefficients bad_guess = WithFingersBentDown(start, {2});
  FitFrameOptions options = ShortFingerFitOptions();
  options.global_generations = 8;
  const FitFrameResult without = FitFrame(objective, start, options);
  const FitFrameResult with = FitFrame(objective, start, options, std::vector<PoseCoefficients>{guess});
  const FitFrameResult with_bad = FitFrame(objective, start, options, std::vector<PoseCoefficients>{bad_guess});
  EXPECT_LT(MeanKeypointError(model, with.pose, truth), 0.5 * MeanKeypointError(model, without.pose, truth));
  EXPECT_LT(with.terms.total, without.terms.total);
  EXPECT_LT(std::abs(with_bad.terms.total - without.terms.total), 0.1 * without.terms.total);
  EXPECT_NO_THROW(FitFrame(objective, start, options, std::vector<PoseCoefficients>(31, truth)));
  EXPECT_THROW(FitFrame(objective, start, options, std::vector<PoseCoefficients>(32, truth)), Error);
}

// A curled finger that the start has bent backwards to the bounds of its knuckles (which shortens it
// in the depth much as the curl does) is brought back by the curl candidates; the swarm alone,
// centred on the start with a tenth of each range as radius, leaves it there.
TEST(FitFrame, CurlCandidatesBringBackACurledFingerTheStartBentBackwards) {
  PoseCoefficients curled = testing::TestHandPose();
  curled[coeff::FingerPhi(2)] = -1.0;
  curled[coeff::FingerKnuckleMid(2)] = -1.0;
  curled[coeff::FingerKnuckleEnd(2)] = -0.7;
  RenderedFitScene scene(curled);
  PoseCoefficients start = curled;
  start[coeff::FingerPhi(2)] = 0.3;
  start[coeff::FingerKnuckleMid(2)] = 0.56;
  start[coeff::FingerKnuckleEnd(2)] = 0.56;
  FitFrameOptions options = ShortFingerFitOptions();
  const FitFrameResult without = FitFrame(scene.objective, start, options);
  options.curl_candidates = true;
  const FitFrameResult with = FitFrame(scene.objective, start, options);
  EXPECT_EQ(without.fingers_recurled, 0);
  EXPECT_GE(with.fingers_recurled, 1);
  EXPECT_LT(with.terms.total, without.terms.total);
  const auto middle_knuckle_error = [&](const PoseCoefficients& pose) {
    return std::abs(pose[coeff::FingerKnuckleMid(2)] - curled[coeff::FingerKnuckleMid(2)]);
  };
  EXPECT_LT(middle_knuckle_error(with.pose), 0.3) << "rad";
  EXPECT_GT(middle_knuckle_error(without.pose), 1.0) << "rad";
  EXPECT_LT(MeanKeypointError(scene.model, with.pose, curled), 0.5 * MeanKeypointError(scene.model, without.pose, curled));
  // On a start already right the candidates change nothing they should not.
  const FitFrameResult from_truth = FitFrame(scene.objective, curled, options);
  EXPECT_LT(middle_knuckle_error(from_truth.pose), 0.15);

  // The same finger brought back after the fit instead: the refined candidate replaces the fit.
  FitFrameOptions refit_options = ShortFingerFitOptions();
  refit_options.curl_refit_generations = 8;
  const FitFrameResult refit = FitFrame(scene.objective, start, refit_options);
  EXPECT_GE(refit.fingers_recurled, 1);
  EXPECT_LT(refit.terms.total, without.terms.total);
  EXPECT_LT(middle_knuckle_error(refit.pose), 0.3) << "rad";
  FitFrameOptions bad = refit_options;
  bad.curl_refit_generations = -1;
  EXPECT_THROW(bad.Check(), Error);
}

TEST(FitFrame, FingerGroupsHoldEveryFingerCoefficientOnce) {
  std::vector<int> seen(kPoseCoefficientCount, 0);
  const std::vector<std::vector<int>> groups = FingerCoefficientGroups();
  ASSERT_EQ(groups.size(), 5u);
  for (const std::vector<int>& group : groups) {
    for (int i : group) ++seen[static_cast<std::size_t>(i)];
  }
  for (int i = 0; i < kPoseCoefficientCount; ++i) {
    EXPECT_EQ(seen[static_cast<std::size_t>(i)], i >= coeff::kThumbTheta ? 1 : 0) << "coefficient " << i;
  }
  // Pairs: the thumb alone, then each two neighbours; the middle fingers are in two pairs.
  const std::vector<std::vector<int>> pairs = FingerCoefficientGroups(true);
  ASSERT_EQ(pairs.size(), 4u);
  EXPECT_EQ(pairs[0], groups[0]);
  for (std::size_t p = 1; p < pairs.size(); ++p) {
    std::vector<int> both = groups[p];
    both.insert(both.end(), groups[p + 1].begin(), groups[p + 1].end());
    EXPECT_EQ(pairs[p], both) << "pair " << p;
  }
}

TEST(FitFrame, SearchBoxHoldsTheStartAndBadOptionsAreErrors) {
  PoseCoefficients start = testing::TestHandPose();
  start[coeff::FingerKnuckleMid(1)] = -5;  // outside its bound
  const FitFrameOptions options;
  const BoxBounds bounds = FitSearchBounds(start, options);
  EXPECT_TRUE(bounds.Contains(start));
  EXPECT_EQ(bounds.upper[coeff::kPositionZ] - bounds.lower[coeff::kPositionZ], 2 * options.position_box_mm);
  EXPECT_EQ(FitSearchRadii(options)[coeff::kPositionX], options.position_radius_mm);
  FitFrameOptions bad;
  bad.position_radius_mm = 0;
  EXPECT_THROW(bad.Check(), Error);
  FitFrameOptions bad_fingers;
  bad_fingers.finger_generations = 3;
  bad_fingers.finger_swarm_size = 1;
  EXPECT_THROW(bad_fingers.Check(), Error);
}

}  // namespace
}  // namespace handpose
