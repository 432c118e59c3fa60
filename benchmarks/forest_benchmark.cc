// Per-frame forest inference (paper section 3): P(hand) of a 640x480 NYU frame, evaluated at every
// pixel and at stride 4 (160x120, the published code's quarter resolution, then upsampled), all cores,
// with and without the early exit on clear background; and the mask clean-up that follows it in the
// tracker (median filter, largest blob, joining, bounded flood fill) on that frame's stride-4 output.
// The forest comes from HANDPOSE_FOREST_FILE (a train-forest output; default: the shipped forest.bin);
// the frame is NYU's test frame 1 from ../shared/data. Either missing: the benchmark reports the reason
// and is skipped.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "handpose/core/camera_presets.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/find_model_file.h"
#include "handpose/forest/clean_hand_mask.h"
#include "handpose/forest/decision_forest.h"

namespace {

struct Inputs {
  handpose::DecisionForest forest;
  cv::Mat depth;
  std::string missing;
};

const Inputs& LoadInputs() {
  static const std::unique_ptr<Inputs> inputs = [] {
    auto loaded = std::make_unique<Inputs>();
    const char* forest_path = std::getenv("HANDPOSE_FOREST_FILE");
    const std::filesystem::path frame = std::filesystem::path(HANDPOSE_SHARED_DATA_DIR) / "nyu" / "depth_1_0000001.png";
    std::filesystem::path forest;
    try {
      forest = handpose::FindModelFile(handpose::kDefaultForestFile, "forest", forest_path != nullptr ? forest_path : "");
    } catch (const handpose::Error& e) {
      loaded->missing = std::string(e.what()) + " (or set HANDPOSE_FOREST_FILE)";
      return loaded;
    }
    if (!std::filesystem::exists(frame)) {
      loaded->missing = frame.string() + " is missing";
    } else {
      loaded->forest = handpose::ReadForestFile(forest);
      loaded->depth = handpose::ReadDepthPng(frame, handpose::NyuCameraIntrinsics());
    }
    return loaded;
  }();
  return *inputs;
}

void BM_HandProbability(benchmark::State& state) {
  const Inputs& inputs = LoadInputs();
  if (!inputs.missing.empty()) {
    state.SkipWithError(inputs.missing.c_str());
    return;
  }
  handpose::ForestInferenceOptions options;
  options.stride = static_cast<int>(state.range(0));
  options.early_exit_trees = static_cast<int>(state.range(1));
  options.refine_boundaries = state.range(2) != 0;
  if (options.refine_boundaries) options.refine_stride = static_cast<int>(state.range(2));
  cv::Mat probability;
  for (auto _ : state) {
    inputs.forest.HandProbability(inputs.depth, options, probability);
    benchmark::DoNotOptimize(probability.data);
  }
  state.counters["trees"] = static_cast<double>(inputs.forest.trees().size());
}
// Arguments: stride, early-exit trees (0: every tree at every pixel), stride of the boundary
// refinement (0: none).
BENCHMARK(BM_HandProbability)
    ->ArgNames({"stride", "early_exit", "refine"})
    ->Args({4, 0, 0})
    ->Args({4, 2, 0})
    ->Args({4, 2, 2})
    ->Args({4, 2, 1})
    ->Args({1, 0, 0})
    ->Args({1, 2, 0})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CleanHandMask(benchmark::State& state) {
  const Inputs& inputs = LoadInputs();
  if (!inputs.missing.empty()) {
    state.SkipWithError(inputs.missing.c_str());
    return;
  }
  handpose::ForestInferenceOptions forest_options;
  forest_options.stride = 4;
  cv::Mat probability;
  inputs.forest.HandProbability(inputs.depth, forest_options, probability);
  handpose::HandMaskCleaner cleaner;
  for (auto _ : state) {
    const cv::Mat& mask = cleaner.Clean(probability, inputs.depth, handpose::HandMaskOptions{});
    benchmark::DoNotOptimize(mask.data);
  }
}
BENCHMARK(BM_CleanHandMask)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
