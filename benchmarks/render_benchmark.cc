// Speed of the GPU depth renderer: poses rendered per second into 64-pose tile grids (the fitting
// stage's swarm), at 64x64 and 128x128 tiles, for the default hand (1.7k vertices). Run with
// HANDPOSE_EGL_PLATFORM=device on an NVIDIA machine for GPU figures; llvmpipe otherwise.
#include <benchmark/benchmark.h>

#include "handpose/core/camera_presets.h"
#include "handpose/render/depth_renderer.h"

namespace handpose {
namespace {

void BM_RenderTiles(benchmark::State& state) {
  static const EglContext context;
  static const HandModel model = LoadHandModel(DefaultHandModelPath());
  const int poses = static_cast<int>(state.range(0));
  const int size = static_cast<int>(state.range(1));
  DepthRendererOptions options;
  options.max_poses = poses;
  options.triangles = static_cast<int>(state.range(3));
  options.scoring = state.range(2) == 2 ? ScoringPath::kCpu : ScoringPath::kGpu;
  DepthRenderer renderer(context, model, options);
  std::vector<PoseCoefficients> swarm(static_cast<std::size_t>(poses), PoseCoefficients::Zero());
  for (int k = 0; k < poses; ++k) {
    swarm[static_cast<std::size_t>(k)].segment<3>(coeff::kPositionX) << 0.5 * k, -0.3 * k, 600;
    swarm[static_cast<std::size_t>(k)][coeff::FingerPhi(k % 4)] = -0.02 * k;
  }
  TileLayout layout;
  layout.camera = NyuCameraIntrinsics();
  layout.region = cv::Rect(180, 100, 280, 280);
  layout.tile_width = size;
  layout.tile_height = size;
  layout.tiles_per_row = 8;
  const bool score = state.range(2) != 0;  // 1: the compute shader sums the tiles, 2: the CPU
  if (score) renderer.SetObservedDepth(renderer.Render(swarm[0], 1.0, layout.camera));
  for (auto _ : state) {
    renderer.RenderTiles(swarm, 1.0, layout);
    if (score) {
      benchmark::DoNotOptimize(renderer.ScoreTiles(30).data());  // reads back 64 floats
    } else {
      renderer.Finish();
    }
  }
  state.counters["poses_per_s"] = benchmark::Counter(static_cast<double>(poses), benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(context.renderer());
}
// Arguments: poses, tile size, the data term (0: none, 1: summed by the compute shader, 2: read back
// and summed on the CPU), triangles drawn (0 = the model's 3,380).
BENCHMARK(BM_RenderTiles)
    ->Args({64, 64, 0, 0})->Args({64, 128, 0, 0})->Args({64, 64, 1, 0})->Args({64, 128, 1, 0})
    ->Args({64, 64, 0, 1000})->Args({64, 128, 0, 1000})->Args({64, 64, 1, 1000})->Args({64, 128, 1, 1000})
    ->Args({64, 64, 2, 1000})->Args({64, 128, 2, 1000})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace handpose

BENCHMARK_MAIN();
