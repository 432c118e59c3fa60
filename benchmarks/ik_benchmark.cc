// Speed of the IK (ik module) per frame on NYU test frames 1-200 (the ground-truth labels as 3D
// targets, or their UV as 2D targets with the palm's depth), each frame started from the previous
// frame's result as in tracking: PrPSO alone, LM alone, PrPSO then LM, and the LM peer (the model
// module's FitKeypoints, Ceres LM on 3D keypoints) measured in the same run, so figures are reported
// as ratios against it. Arguments: /dof (23 or 42)/threads. Without ../shared/data it uses the
// default hand and skips nothing but the NYU frames: it then reports an error.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "handpose/core/camera_presets.h"
#include "handpose/core/joints_text.h"
#include "handpose/ik/initial_ik_pose.h"
#include "handpose/ik/make_pose_record.h"
#include "handpose/ik/solve_ik_sequence.h"
#include "handpose/model/fit_keypoints.h"
#include "handpose/model/nyu_keypoint_targets.h"

namespace handpose {
namespace {

constexpr int kFrames = 200;

struct Data {
  HandModel model;
  JointFrames labels;
};

const Data* LoadData() {
  static const Data* data = []() -> const Data* {
    const std::filesystem::path root(HANDPOSE_SHARED_DATA_DIR);
    const auto model = root / "libhand/hand_palm_parent_medium_wrist_dec_0.05_right.dae";
    const auto labels = root / "nyu/nyu_test_groundtruth_label_0001-2000.txt";
    if (!std::filesystem::exists(model) || !std::filesystem::exists(labels)) return nullptr;
    JointFrames frames = ReadJointsText(labels);
    frames.resize(kFrames);
    return new Data{LoadHandModel(model), frames};
  }();
  return data;
}

std::vector<std::vector<IkTarget>> Targets(const Data& data, bool two_d) {
  const std::vector<int> keypoints = NyuEvaluationKeypoints(data.model);
  std::vector<std::vector<IkTarget>> frames;
  for (const JointFrame& frame : data.labels) {
    std::vector<IkTarget> targets;
    for (int i = 0; i < 14; ++i) {
      IkTarget target;
      target.keypoint = keypoints[static_cast<std::size_t>(i)];
      target.uvd = frame.row(i).transpose();
      target.has_depth = !two_d || i >= 11;  // 11..13: PALM_1..3
      if (!target.has_depth) target.uvd.z() = 0;
      targets.push_back(target);
    }
    frames.push_back(targets);
  }
  return frames;
}

// fast: the configuration tuned for tracking speed (16 particles, 20 generations, dense LM, 8 iterations).
void RunIk(benchmark::State& state, IkMethod method, bool two_d, bool fast = false) {
  const Data* data = LoadData();
  if (data == nullptr) {
    state.SkipWithError("../shared/data (LibHand model, NYU labels) is absent");
    return;
  }
  const IkObjective objective(data->model, NyuCameraIntrinsics());
  const std::vector<std::vector<IkTarget>> frames = Targets(*data, two_d);
  IkSolverOptions options;
  options.method = method;
  options.reduced = state.range(0) == 23;
  options.parallel.num_threads = static_cast<int>(state.range(1));
  if (fast) {
    options.swarm_size = 16;
    options.generations = 20;
    options.lm.backend = IkLevenbergMarquardtBackend::kDense;
    options.lm.max_iterations = 8;
  }
  IkSequenceOptions sequence;
  sequence.solver = options;
  const double scale = EstimateIkScale(objective, frames, sequence);
  IkSolver solver(objective, options);
  PoseCoefficients pose = InitialIkPose(objective, frames[0], scale);
  std::size_t f = 0;
  double residual = 0;
  std::int64_t solved = 0;
  for (auto _ : state) {
    const IkResult result = solver.Solve(frames[f], pose, scale, f);
    pose = result.coefficients;
    residual += MakePoseRecord(objective, 1, result, frames[f]).residual_px;
    ++solved;
    f = (f + 1) % frames.size();
    if (f == 0) pose = InitialIkPose(objective, frames[0], scale);
  }
  state.counters["residual_px"] = residual / static_cast<double>(solved);
}

void BM_IkSwarm(benchmark::State& state) { RunIk(state, IkMethod::kSwarm, false); }
void BM_IkLm(benchmark::State& state) { RunIk(state, IkMethod::kLevenbergMarquardt, false); }
void BM_IkSwarmThenLm(benchmark::State& state) { RunIk(state, IkMethod::kSwarmThenLevenbergMarquardt, false); }
void BM_IkSwarmThenDenseLmFast(benchmark::State& state) {
  RunIk(state, IkMethod::kSwarmThenLevenbergMarquardt, false, true);
}
void BM_IkSwarmThenLm2d(benchmark::State& state) { RunIk(state, IkMethod::kSwarmThenLevenbergMarquardt, true); }

// The peer: model/fit_keypoints.h (Ceres LM on 3D keypoints, its default budget), from the previous frame.
void BM_LmPeer(benchmark::State& state) {
  const Data* data = LoadData();
  if (data == nullptr) {
    state.SkipWithError("../shared/data (LibHand model, NYU labels) is absent");
    return;
  }
  std::vector<std::vector<KeypointTarget>> frames;
  for (const JointFrame& frame : data->labels) frames.push_back(NyuEvaluationTargets(data->model, frame, NyuCameraIntrinsics()));
  KeypointFitOptions options;
  options.reduced = state.range(0) == 23;
  options.scale = 1.0285;
  std::optional<PoseCoefficients> pose;
  std::size_t f = 0;
  double residual = 0;
  std::int64_t solved = 0;
  for (auto _ : state) {
    const KeypointFit fit = FitKeypoints(data->model, frames[f], pose, options);
    pose = fit.coefficients;
    residual += fit.mean_error_mm;
    ++solved;
    f = (f + 1) % frames.size();
    if (f == 0) pose.reset();
  }
  state.counters["residual_mm"] = residual / static_cast<double>(solved);
}

BENCHMARK(BM_LmPeer)->Args({23, 1})->Args({42, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IkLm)->Args({23, 1})->Args({42, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IkSwarm)->Args({23, 1})->Args({23, 2})->Args({42, 2})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IkSwarmThenLm)->Args({23, 1})->Args({23, 2})->Args({42, 2})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IkSwarmThenDenseLmFast)->Args({23, 1})->Args({23, 2})->Args({42, 2})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IkSwarmThenLm2d)->Args({23, 2})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace handpose

BENCHMARK_MAIN();
