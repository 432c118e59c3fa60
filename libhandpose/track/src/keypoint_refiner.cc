#include "handpose/track/keypoint_refiner.h"

#include <cmath>
#include <optional>
#include <span>
#include <string>

#include "handpose/convnet/preprocess_hand.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

// The options, checked before the engine is built from them.
const KeypointRefinerOptions& Checked(const KeypointRefinerOptions& options) {
  options.Check();
  return options;
}

}  // namespace

void KeypointRefinerOptions::Check() const {
  inference.Check();
  peaks.Check();
  depth_lookup.Check();
  CheckInput(std::isfinite(min_confidence) && min_confidence >= 0 && min_confidence <= 1, "KeypointRefinerOptions",
             "min_confidence must lie in [0, 1]");
  CheckInput(std::isfinite(max_move) && max_move > 0 && max_move <= 2, "KeypointRefinerOptions",
             "max_move must lie in (0, 2]");
}

KeypointRefiner::KeypointRefiner(const ConvNetModel& model, const CameraIntrinsics& camera,
                                 const KeypointRefinerOptions& options)
    : model_(&model),
      camera_(camera),
      options_(options),
      engine_(model.architecture, model.parameters, Checked(options).inference),
      levels_(model.architecture.banks.size()) {
  CheckInput(static_cast<int>(model.architecture.banks.size()) == model.preprocessing.levels, "KeypointRefiner",
             "the refiner's banks do not match its preprocessing's pyramid levels");
}

int KeypointRefiner::Refine(const cv::Mat& depth, double hand_depth_mm, std::vector<KeypointObservation>& observations,
                            std::span<const double> radii_mm) {
  const NetworkArchitecture& arch = model_->architecture;
  CheckInput(static_cast<int>(observations.size()) == arch.heatmaps, "KeypointRefiner",
             std::to_string(observations.size()) + " keypoints for a refiner of " + std::to_string(arch.heatmaps) +
                 " heat maps");
  CheckInput(radii_mm.empty() || radii_mm.size() == observations.size(), "KeypointRefiner",
             std::to_string(radii_mm.size()) + " radii for " + std::to_string(observations.size()) + " keypoints");
  const int size = arch.heatmap_size;
  const auto map_size = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
  int moved = 0;
  for (std::size_t k = 0; k < observations.size(); ++k) {
    KeypointObservation& observation = observations[k];
    if (!(observation.confidence > 0)) continue;
    const std::optional<double> surface = LookUpDepth(depth, camera_, observation.uv, hand_depth_mm, options_.depth_lookup);
    const double offset = options_.depth_lookup.surface_offset_mm +
                          (radii_mm.empty() ? 0.0 : options_.depth_lookup.radius_offset_factor * radii_mm[k]);
    const double center_depth = surface ? *surface + offset : hand_depth_mm;
    const HandInput input = PreprocessHand(depth, camera_, Eigen::Vector3d(observation.uv.x(), observation.uv.y(), center_depth),
                                           model_->preprocessing);
    for (std::size_t level = 0; level < input.pyramid.size(); ++level) levels_[level] = input.pyramid[level].ptr<float>();
    const std::span<const float> maps = engine_.Run(levels_);
    const HeatmapPeak peak = FitHeatmapPeak(maps.subspan(k * map_size, map_size), size, options_.peaks);
    if (!peak.valid || peak.confidence < options_.min_confidence) continue;
    const Eigen::Vector2d uv = input.crop.GridToImage(peak.uv, size);
    if ((uv - observation.uv).norm() > options_.max_move * 0.5 * input.crop.side_px) continue;
    observation.uv = uv;
    ++moved;
  }
  return moved;
}

}  // namespace handpose
