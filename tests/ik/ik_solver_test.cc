#include "handpose/ik/ik_solver.h"

#include <gtest/gtest.h>

#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"
#include "handpose/ik/find_person_scales.h"
#include "handpose/ik/initial_ik_pose.h"
#include "handpose/ik/make_pose_record.h"
#include "handpose/ik/solve_ik_sequence.h"
#include "handpose/model/reduced_pose.h"
#include "testing/libhand_model.h"

namespace handpose {
namespace {

// A pose inside the 23-DOF reduction: moved, turned, fingers and thumb bent.
PoseCoefficients KnownPose(double phase = 0) {
  ReducedPose reduced = ReducedPose::Zero();
  reduced.head<3>() << 15 + 10 * phase, -20, 640 + 20 * phase;
  reduced.segment<3>(3) << 0.25, -0.3 + 0.2 * phase, 0.1;
  reduced[7] = -0.3;   // THUMB_PHI
  reduced[9] = -0.4;   // THUMB_K1_PHI
  reduced[12] = -0.5 - 0.3 * phase;  // F0 PHI
  reduced[13] = -0.6;  // F0 CURL
  reduced[16] = -0.2;  // F1 CURL
  reduced[18] = -0.7 + 0.2 * phase;  // F2 PHI
  reduced[20] = 0.1;   // F3 THETA
  return ExpandReducedPose(reduced);
}

// The 14 NYU keypoints of a pose as targets; 3D where has_depth says so.
std::vector<IkTarget> TargetsOf(const IkObjective& objective, const PoseCoefficients& pose, double scale,
                                bool palm_depth_only) {
  const std::vector<Eigen::Vector3d> positions = objective.model().KeypointPositions(pose, scale);
  std::vector<IkTarget> targets;
  for (int k : NyuEvaluationKeypoints(objective.model())) {
    IkTarget target;
    target.keypoint = k;
    target.uvd = XyzToUvd(objective.camera(), positions[static_cast<std::size_t>(k)]);
    target.has_depth = !palm_depth_only || objective.model().keypoints()[static_cast<std::size_t>(k)].group == "PALM";
    if (!target.has_depth) target.uvd.z() = 0;
    targets.push_back(target);
  }
  return targets;
}

double MeanKeypointError(const HandModel& model, const PoseCoefficients& a, const PoseCoefficients& b, double scale) {
  const auto pa = model.KeypointPositions(a, scale);
  const auto pb = model.KeypointPositions(b, scale);
  double sum = 0;
  for (int k : NyuEvaluationKeypoints(model)) sum += (pa[static_cast<std::size_t>(k)] - pb[static_cast<std::size_t>(k)]).norm();
  return sum / 14;
}

PoseCoefficients Perturbed(const PoseCoefficients& pose) {
  PoseCoefficients start = pose;
  start.head<3>() += Eigen::Vector3d(8, -6, 10);
  start.segment<3>(3) += Eigen::Vector3d(0.1, 0.08, -0.05);
  for (int i = coeff::kWristTheta; i < kPoseCoefficientCount; ++i) start[i] *= 0.7;
  return start;
}

class IkSolverTest : public ::testing::TestWithParam<IkMethod> {};

TEST_P(IkSolverTest, RecoversAKnownPoseFromItsOwnKeypoints) {
  const HandModel& model = testing::DefaultHandModel();
  const IkObjective objective(model, NyuCameraIntrinsics());
  const PoseCoefficients truth = KnownPose();
  const std::vector<IkTarget> targets = TargetsOf(objective, truth, 1.0, false);
  IkSolverOptions options;
  options.method = GetParam();
  IkSolver solver(objective, options);
  const PoseCoefficients start = Perturbed(truth);
  const double start_error = MeanKeypointError(model, start, truth, 1.0);
  const IkResult result = solver.Solve(targets, start, 1.0, 0);
  const double error = MeanKeypointError(model, result.coefficients, truth, 1.0);
  EXPECT_GT(start_error, 10);
  EXPECT_LT(error, GetParam() == IkMethod::kSwarm ? 5.0 : 0.5) << ToString(GetParam());
  EXPECT_LT(result.value, objective.Value(start, 1.0, targets));
}

INSTANTIATE_TEST_SUITE_P(Methods, IkSolverTest,
                         ::testing::Values(IkMethod::kSwarm, IkMethod::kLevenbergMarquardt,
                                           IkMethod::kSwarmThenLevenbergMarquardt, IkMethod::kBetterOfBoth));

TEST(IkSolver, DenseLevenbergMarquardtRecoversAKnownPose) {
  const HandModel& model = testing::DefaultHandModel();
  const IkObjective objective(model, NyuCameraIntrinsics());
  const PoseCoefficients truth = KnownPose();
  const std::vector<IkTarget> targets = TargetsOf(objective, truth, 1.0, false);
  for (bool reduced : {true, false}) {
    IkSolverOptions options;
    options.method = IkMethod::kLevenbergMarquardt;
    options.reduced = reduced;
    options.lm.backend = IkLevenbergMarquardtBackend::kDense;
    IkSolver solver(objective, options);
    const IkResult result = solver.Solve(targets, Perturbed(truth), 1.0, 0);
    EXPECT_LT(MeanKeypointError(model, result.coefficients, truth, 1.0), 0.5) << (reduced ? 23 : 42) << " DOF";
    EXPECT_GT(result.lm_iterations, 1);
  }
}

// The thumb's three targets lost (hidden behind the palm): nothing in the targets says where the thumb
// is, and it stays wherever the start put it; the articulation prior brings it to the previous frame's
// angles (here the truth) while the targets fit the rest.
TEST(IkSolver, TheArticulationPriorHoldsAnAngleNoTargetSees) {
  const HandModel& model = testing::DefaultHandModel();
  const PoseCoefficients truth = KnownPose();
  const auto solve_without_thumb = [&](double prior_weight) {
    IkObjectiveOptions objective_options;
    objective_options.articulation_prior_weight = prior_weight;
    IkObjective objective(model, NyuCameraIntrinsics(), objective_options);
    std::vector<IkTarget> targets = TargetsOf(objective, truth, 1.0, false);
    std::erase_if(targets, [&](const IkTarget& t) {
      return model.keypoints()[static_cast<std::size_t>(t.keypoint)].group == "TH";
    });
    EXPECT_EQ(targets.size(), 11u);
    objective.SetArticulationPrior(truth);
    EXPECT_EQ(objective.ResidualCount(targets.size()), prior_weight > 0 ? 33 + 36 : 33);
    IkSolver solver(objective, IkSolverOptions());
    const PoseCoefficients fitted = solver.Solve(targets, Perturbed(truth), 1.0, 3).coefficients;
    EXPECT_LT(MeanKeypointError(model, fitted, truth, 1.0), prior_weight > 0 ? 0.5 : 10);
    double thumb_error = 0;
    for (int c = coeff::kThumbTheta; c <= coeff::kThumbK2Phi; ++c) thumb_error += std::abs(fitted[c] - truth[c]);
    return thumb_error;
  };
  const double free_thumb = solve_without_thumb(0);
  const double held_thumb = solve_without_thumb(1000);
  EXPECT_GT(free_thumb, 0.1) << "the start's thumb, 0.7 of the truth's angles";
  EXPECT_LT(held_thumb, 0.01) << "free: " << free_thumb;
}

// A pose the 23-DOF reduction cannot hold (the wrist bent, one finger's last knuckle bent apart from
// its middle one): the swarm in the reduction then LM on all 42 coefficients reaches it; LM in the
// reduction does not.
TEST(IkSolver, LocalSolverOnAllCoefficientsFitsWhatTheReductionCannot) {
  const HandModel& model = testing::DefaultHandModel();
  const IkObjective objective(model, NyuCameraIntrinsics());
  PoseCoefficients truth = KnownPose();
  truth[coeff::kWristTheta] = 0.4;
  truth[coeff::FingerKnuckleEnd(1)] = -1.2;
  const std::vector<IkTarget> targets = TargetsOf(objective, truth, 1.0, false);
  PoseCoefficients start = Perturbed(truth);
  start[coeff::kWristTheta] = 0;
  start[coeff::FingerKnuckleEnd(1)] = start[coeff::FingerKnuckleMid(1)];
  double error[2] = {0, 0};
  for (bool all : {false, true}) {
    IkSolverOptions options;
    options.lm_all_coefficients = all;
    IkSolver solver(objective, options);
    error[all ? 1 : 0] = MeanKeypointError(model, solver.Solve(targets, start, 1.0, 0).coefficients, truth, 1.0);
  }
  EXPECT_GT(error[0], 0.5) << "the reduction holds the start's wrist and couples the knuckles";
  EXPECT_LT(error[1], 0.1);
}

TEST(IkSolver, TwoDimensionalTargetsWithPalmDepthFitTheImage) {
  const HandModel& model = testing::DefaultHandModel();
  const IkObjective objective(model, NyuCameraIntrinsics());
  const PoseCoefficients truth = KnownPose();
  const std::vector<IkTarget> targets = TargetsOf(objective, truth, 1.0, true);
  int three_d = 0;
  for (const IkTarget& target : targets) three_d += target.has_depth ? 1 : 0;
  ASSERT_EQ(three_d, 3);  // PALM_1..3 of the 14
  IkSolver solver(objective, {});
  const IkResult result = solver.Solve(targets, Perturbed(truth), 1.0, 0);
  const PoseRecord record = MakePoseRecord(objective, 1, result, targets);
  EXPECT_LT(record.residual_px, 0.3);
  EXPECT_LT(record.residual_mm, 1.0);  // the palm's depth
  EXPECT_LT((result.coefficients.head<3>() - truth.head<3>()).norm(), 3.0);
}

// The record's residuals weigh each target as the IK does: a target moved 40 px (and 30 mm deeper)
// at a quarter of the others' confidence adds a quarter as much to the means.
TEST(MakePoseRecord, ResidualsAreConfidenceWeightedMeans) {
  const HandModel& model = testing::DefaultHandModel();
  const IkObjective objective(model, NyuCameraIntrinsics());
  const PoseCoefficients truth = KnownPose();
  std::vector<IkTarget> targets = TargetsOf(objective, truth, 1.0, false);
  const Eigen::Vector3d moved_xyz_before = UvdToXyz(objective.camera(), targets[0].uvd);
  targets[0].uvd += Eigen::Vector3d(40, 0, 30);
  targets[0].confidence = 0.25;
  const double moved_mm = (UvdToXyz(objective.camera(), targets[0].uvd) - moved_xyz_before).norm();
  IkResult at_truth;
  at_truth.coefficients = truth;
  const PoseRecord record = MakePoseRecord(objective, 1, at_truth, targets);
  const double total_weight = 0.25 + static_cast<double>(targets.size() - 1);
  EXPECT_NEAR(record.residual_px, 0.25 * 40 / total_weight, 1e-6);
  EXPECT_NEAR(record.residual_mm, 0.25 * moved_mm / total_weight, 1e-6);
  EXPECT_DOUBLE_EQ(record.keypoints[0].confidence, 0.25);
}

TEST(IkSolver, SameSeedSameResultForAnyThreadCount) {
  const HandModel& model = testing::DefaultHandModel();
  const IkObjective objective(model, NyuCameraIntrinsics());
  const std::vector<IkTarget> targets = TargetsOf(objective, KnownPose(), 1.0, false);
  std::vector<IkResult> results;
  for (int threads : {1, 2, 4}) {
    IkSolverOptions options;
    options.method = IkMethod::kSwarm;
    options.parallel.num_threads = threads;
    options.seed = 11;
    IkSolver solver(objective, options);
    results.push_back(solver.Solve(targets, Perturbed(KnownPose()), 1.0, 5));
  }
  EXPECT_EQ(results[0].coefficients, results[1].coefficients);
  EXPECT_EQ(results[0].coefficients, results[2].coefficients);
  // Another seed or another frame gives another swarm.
  IkSolverOptions options;
  options.method = IkMethod::kSwarm;
  options.seed = 12;
  IkSolver other(objective, options);
  EXPECT_NE(other.Solve(targets, Perturbed(KnownPose()), 1.0, 5).coefficients, results[0].coefficients);
}

TEST(IkSolver, BadInputIsAnError) {
  const HandModel& model = testing::DefaultHandModel();
  const IkObjective objective(model, NyuCameraIntrinsics());
  IkSolver solver(objective, {});
  EXPECT_THROW(solver.Solve({}, KnownPose(), 1.0, 0), Error);
  PoseCoefficients nan = KnownPose();
  nan[3] = NAN;
  EXPECT_THROW(solver.Solve(TargetsOf(objective, KnownPose(), 1.0, false), nan, 1.0, 0), Error);
  IkSolverOptions bad;
  bad.generations = 0;
  EXPECT_THROW(IkSolver(objective, bad), Error);
  EXPECT_THROW(ParseIkMethod("newton"), Error);
}

TEST(SolveIkSequence, EstimatesTheUserScaleAndTracks) {
  const HandModel& model = testing::DefaultHandModel();
  const IkObjective objective(model, NyuCameraIntrinsics());
  const double scale = 1.08;
  std::vector<std::vector<IkTarget>> frames;
  std::vector<PoseCoefficients> truth;
  for (int f = 0; f < 12; ++f) {
    truth.push_back(KnownPose(f / 11.0));
    frames.push_back(TargetsOf(objective, truth.back(), scale, false));
  }
  IkSequenceOptions options;
  options.scale_frames = 6;
  EXPECT_NEAR(EstimateIkScale(objective, frames, options), scale, 0.01);
  const IkSequenceResult result = SolveIkSequence(objective, frames, options);
  EXPECT_NEAR(result.scale, scale, 0.01);
  ASSERT_EQ(result.frames.size(), frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    EXPECT_LT(MeanKeypointError(model, result.frames[f].coefficients, truth[f], scale), 1.0) << "frame " << f + 1;
  }
  frames[3].resize(2);
  EXPECT_THROW(SolveIkSequence(objective, frames, options), Error);
}

// Two people in one sequence (hands of scale 1.0, then 0.88, as NYU's test set holds two): the change
// is found at its frame and each person fitted at its own scale; one person stays one.
TEST(FindPersonScales, FindsWhereTheHandsSizeChanges) {
  const HandModel& model = testing::DefaultHandModel();
  const IkObjective objective(model, NyuCameraIntrinsics());
  std::vector<std::vector<IkTarget>> frames;
  for (int f = 0; f < 230; ++f) frames.push_back(TargetsOf(objective, KnownPose((f % 25) / 24.0), f < 130 ? 1.0 : 0.88, false));
  IkSequenceOptions options;
  options.scale_frames = 6;
  options.people.min_person_frames = 60;
  // The small dense LM throughout: the test is of the people found, and runs under the sanitizers too.
  options.scale_fit.backend = IkLevenbergMarquardtBackend::kDense;
  options.solver.lm.backend = IkLevenbergMarquardtBackend::kDense;
  const std::vector<PersonScale> people = FindPersonScales(objective, frames, options);
  ASSERT_EQ(people.size(), 2u);
  EXPECT_EQ(people[0].first_frame, 0);
  EXPECT_EQ(people[1].first_frame, 130);
  EXPECT_NEAR(people[0].scale, 1.0, 0.01);
  EXPECT_NEAR(people[1].scale, 0.88, 0.01);

  options.solver.method = IkMethod::kLevenbergMarquardt;
  const IkSequenceResult result = SolveIkSequence(objective, frames, options);
  ASSERT_EQ(result.people.size(), 2u);
  EXPECT_EQ(result.scale, result.people[0].scale);
  EXPECT_EQ(result.frames[129].scale, result.people[0].scale);
  EXPECT_EQ(result.frames[130].scale, result.people[1].scale);
  // One scale for both, the first person's: the second's frames fit worse.
  options.per_person_scale = false;
  const IkSequenceResult one = SolveIkSequence(objective, frames, options);
  ASSERT_EQ(one.people.size(), 1u);
  EXPECT_EQ(one.frames[130].scale, one.scale);
  EXPECT_GT(one.frames[200].value, 10 * result.frames[200].value + 1);

  // The same person throughout, or a change too small or too short: one person.
  std::vector<std::vector<IkTarget>> same(frames.begin(), frames.begin() + 130);
  EXPECT_EQ(FindPersonScales(objective, same, options).size(), 1u);
  options.people.min_scale_change = 0.2;
  EXPECT_EQ(FindPersonScales(objective, frames, options).size(), 1u);
  options.people.min_scale_change = 0.04;
  options.people.min_person_frames = 120;
  EXPECT_EQ(FindPersonScales(objective, frames, options).size(), 1u);
  options.people.sample_step = 0;
  EXPECT_THROW(FindPersonScales(objective, frames, options), Error);
}

}  // namespace
}  // namespace handpose
