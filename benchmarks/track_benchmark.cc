// The whole real-time pipeline per frame (paper Fig. 2 and its 24.9 ms with a GPU): HandTracker on a
// sequence of depth frames in order, with the stage split as counters (mean ms a frame of forest,
// mask, preprocess, convnet, targets, ik). Models and frames come from the environment:
//   HANDPOSE_FOREST_FILE   a train-forest output (default: the shipped forest.bin)
//   HANDPOSE_CONVNET_FILE  a train-convnet output, or several separated by ':' (an ensemble,
//                          heatmap_ensemble.h; default: the shipped convnet.bin)
//   HANDPOSE_TRACK_DATA    a dataset folder (depth_1_<frame>.png ...); default: NYU test frame 1
//   HANDPOSE_HAND_MODEL    the hand model (default: the default hand)
// Without models the benchmark reports why and is skipped. BM_TrackHands times MultiHandTracker (each
// track's side decided, track --hands N --side either) at 1 and 2 hands at most on the same frames:
// on a two-hand set (synth --hands 2) the ratio of the two is what the second hand costs.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "handpose/convnet/convnet_model_file.h"
#include "handpose/convnet/weight_precision.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/find_model_file.h"
#include "handpose/forest/decision_forest.h"
#include "handpose/model/hand_model.h"
#include "handpose/track/depth_directory_source.h"
#include "handpose/track/hand_tracker.h"
#include "handpose/track/multi_hand_tracker.h"

namespace {

// The tracker's defaults with the forest, the network and the IK on this many threads.
handpose::HandTrackerOptions OptionsWithThreads(int threads) {
  handpose::HandTrackerOptions options;
  options.forest.parallel.num_threads = threads;
  options.convnet.parallel.num_threads = threads;
  options.ik.parallel.num_threads = threads;
  return options;
}

struct Inputs {
  handpose::DecisionForest forest;
  std::vector<handpose::ConvNetModel> convnets;
  std::vector<const handpose::ConvNetModel*> networks;
  std::unique_ptr<handpose::HandModel> model;
  std::vector<cv::Mat> frames;
  std::string missing;
};

const Inputs& LoadInputs() {
  static const std::unique_ptr<Inputs> inputs = [] {
    auto loaded = std::make_unique<Inputs>();
    const char* forest = std::getenv("HANDPOSE_FOREST_FILE");
    const char* convnet = std::getenv("HANDPOSE_CONVNET_FILE");
    const char* data = std::getenv("HANDPOSE_TRACK_DATA");
    std::string convnets;
    try {
      loaded->forest = handpose::ReadForestFile(
          handpose::FindModelFile(handpose::kDefaultForestFile, "forest", forest != nullptr ? forest : ""));
      convnets = convnet != nullptr ? convnet : handpose::FindModelFile(handpose::kDefaultConvNetFile, "ConvNet").string();
    } catch (const handpose::Error& e) {
      loaded->missing = std::string(e.what()) + " (or set HANDPOSE_FOREST_FILE and HANDPOSE_CONVNET_FILE)";
      return loaded;
    }
    std::istringstream paths(convnets);
    for (std::string path; std::getline(paths, path, ':');) loaded->convnets.push_back(handpose::ReadConvNetFile(path));
    for (const handpose::ConvNetModel& network : loaded->convnets) loaded->networks.push_back(&network);
    loaded->model = std::make_unique<handpose::HandModel>(handpose::LoadHandModel(handpose::DefaultHandModelPath()));
    const handpose::CameraIntrinsics camera = handpose::NyuCameraIntrinsics();
    if (data != nullptr) {
      handpose::DepthDirectorySource source(data, camera);
      while (const auto frame = source.Next()) {
        if (frame->error.empty()) loaded->frames.push_back(frame->depth);
      }
    } else {
      loaded->frames.push_back(handpose::ReadDepthPng(
          std::filesystem::path(HANDPOSE_SHARED_DATA_DIR) / "nyu" / "depth_1_0000001.png", camera));
    }
    return loaded;
  }();
  return *inputs;
}

// Arguments: threads, whether the depth refinement runs (1: the defaults, 0: the paper's pipeline
// without it, 2: 3 LM iterations a round with the pixels and silhouette at 100 each),
// the network's passes a frame (HandTrackerOptions::test_time_crops), whether it runs again while
// tracking on a crop centred on its first pass's keypoints (recenter_while_tracking),
// the storage of its fully connected weights (the index in kWeightPrecisions: 0 fp32, 1 bf16, 2 int8),
// and the coasting rule (1: the defaults; 0: a 30 mm bar without the surface check).
void BM_TrackFrame(benchmark::State& state) {
  const Inputs& inputs = LoadInputs();
  if (!inputs.missing.empty()) {
    state.SkipWithError(inputs.missing.c_str());
    return;
  }
  handpose::HandTrackerOptions options = OptionsWithThreads(static_cast<int>(state.range(0)));
  if (state.range(1) == 0) options.refine.point_weight = 0;
  if (state.range(1) == 2) {
    options.refine.iterations_per_round = 3;
    options.refine.point_weight = 100;
    options.refine.silhouette_weight = 100;
  }
  options.test_time_crops = static_cast<int>(state.range(2));
  options.recenter_while_tracking = state.range(3) != 0;
  options.convnet.fc_precision = handpose::kWeightPrecisions.at(static_cast<std::size_t>(state.range(4)));
  if (state.range(5) == 0) {
    options.coast_residual_mm = 30;
    options.coast_surface_check = false;
  }
  handpose::HandTracker tracker(inputs.forest, inputs.networks, *inputs.model, handpose::NyuCameraIntrinsics(), options);
  std::map<std::string, double> stage_ms;
  std::int64_t frames = 0, found = 0;
  for (auto _ : state) {
    const cv::Mat& depth = inputs.frames[static_cast<std::size_t>(frames) % inputs.frames.size()];
    const handpose::TrackedFrame& result = tracker.Track(depth, static_cast<int>(frames) + 1);
    for (const auto& [stage, ms] : result.record.timings_ms) stage_ms[stage] += ms;
    ++frames;
    found += result.hand_found ? 1 : 0;
  }
  for (const auto& [stage, ms] : stage_ms) state.counters[stage + "_ms"] = ms / static_cast<double>(frames);
  state.counters["found"] = static_cast<double>(found) / static_cast<double>(frames);
}
BENCHMARK(BM_TrackFrame)
    ->ArgsProduct({{2, 1}, {0, 1}, {1, 3}, {0}, {2}, {1}})
    ->ArgsProduct({{2, 1}, {1}, {1}, {1}, {2}, {1}})
    ->ArgsProduct({{2}, {1}, {1}, {0, 1}, {1}, {1}})
    ->ArgsProduct({{2}, {1}, {1}, {1}, {2}, {0}})
    ->ArgsProduct({{2}, {2}, {1}, {1}, {2}, {1}})
    ->ArgNames({"threads", "refine", "crops", "recentre", "fc", "coast"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Arguments: threads, hands at most.
void BM_TrackHands(benchmark::State& state) {
  const Inputs& inputs = LoadInputs();
  if (!inputs.missing.empty()) {
    state.SkipWithError(inputs.missing.c_str());
    return;
  }
  const handpose::HandTrackerOptions options = OptionsWithThreads(static_cast<int>(state.range(0)));
  handpose::MultiHandOptions multi;
  multi.max_hands = static_cast<int>(state.range(1));
  multi.side = std::nullopt;
  handpose::MultiHandTracker tracker(inputs.forest, inputs.networks, *inputs.model, handpose::NyuCameraIntrinsics(),
                                     options, multi);
  std::int64_t frames = 0, hands = 0;
  double shared_ms = 0;
  for (auto _ : state) {
    const cv::Mat& depth = inputs.frames[static_cast<std::size_t>(frames) % inputs.frames.size()];
    hands += static_cast<std::int64_t>(tracker.Track(depth, static_cast<int>(frames) + 1).size());
    shared_ms += tracker.shared_ms();
    ++frames;
  }
  state.counters["hands"] = static_cast<double>(hands) / static_cast<double>(frames);
  state.counters["shared_ms"] = shared_ms / static_cast<double>(frames);
}
BENCHMARK(BM_TrackHands)
    ->ArgsProduct({{2, 1}, {1, 2}})
    ->ArgNames({"threads", "hands"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
