#include "handpose/ik/make_ik_targets.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "handpose/core/error.h"

namespace handpose {
namespace {

// The window is at most this wide, so the readings fit a fixed buffer (no allocation per lookup).
constexpr int kMaxWindow = 15;

}  // namespace

void DepthLookupOptions::Check() const {
  CheckInput(window >= 1 && window % 2 == 1 && window <= kMaxWindow, "DepthLookupOptions",
             "window must be odd and in [1, " + std::to_string(kMaxWindow) + "]");
  CheckInput(std::isfinite(band_mm), "DepthLookupOptions", "band_mm must be finite");
  CheckInput(std::isfinite(surface_offset_mm), "DepthLookupOptions", "surface_offset_mm must be finite");
  CheckInput(std::isfinite(radius_offset_factor) && radius_offset_factor >= 0, "DepthLookupOptions",
             "radius_offset_factor must be >= 0");
  CheckInput(min_readings >= 1 && min_readings <= window * window, "DepthLookupOptions",
             "min_readings must be in [1, window^2]");
}

std::optional<double> LookUpDepth(const cv::Mat& depth, const CameraIntrinsics& camera, const Eigen::Vector2d& uv,
                                  double hand_depth_mm, const DepthLookupOptions& options, const cv::Mat& mask) {
  if (depth.empty() || !uv.allFinite()) return std::nullopt;
  CheckInput(depth.type() == CV_16UC1, "LookUpDepth", "the depth image must be CV_16UC1");
  CheckInput(mask.empty() || (mask.type() == CV_8UC1 && mask.size() == depth.size()), "LookUpDepth",
             "the mask must be CV_8UC1 of the depth image's size");
  const int cu = static_cast<int>(std::lround(uv.x()));
  const int cv_ = static_cast<int>(std::lround(uv.y()));
  const int half = options.window / 2;
  const bool banded = options.band_mm > 0 && hand_depth_mm > 0;
  std::array<double, kMaxWindow * kMaxWindow> readings{};
  int count = 0;
  for (int v = std::max(0, cv_ - half); v <= std::min(depth.rows - 1, cv_ + half); ++v) {
    const std::uint16_t* row = depth.ptr<std::uint16_t>(v);
    const std::uint8_t* on_hand = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(v);
    for (int u = std::max(0, cu - half); u <= std::min(depth.cols - 1, cu + half); ++u) {
      if (row[u] == 0 || (on_hand != nullptr && on_hand[u] == 0)) continue;
      const double mm = row[u] * camera.depth_unit_mm;
      if (banded && std::abs(mm - hand_depth_mm) > options.band_mm) continue;
      readings[static_cast<std::size_t>(count++)] = mm;
    }
  }
  if (count < options.min_readings) return std::nullopt;
  // The median; an even count takes the mean of the two middle readings.
  auto* begin = readings.data();
  auto* middle = begin + count / 2;
  std::nth_element(begin, middle, begin + count);
  if (count % 2 == 1) return *middle;
  const double upper = *middle;
  const double lower = *std::max_element(begin, middle);
  return 0.5 * (lower + upper);
}

void MakeIkTargets(const std::vector<int>& keypoints, const std::vector<KeypointObservation>& observations,
                   const cv::Mat& depth, const CameraIntrinsics& camera, double hand_depth_mm,
                   const DepthLookupOptions& options, std::vector<IkTarget>& targets, const cv::Mat& mask,
                   std::span<const double> radii_mm) {
  options.Check();
  CheckInput(keypoints.size() == observations.size(), "MakeIkTargets",
             std::to_string(observations.size()) + " observations for " + std::to_string(keypoints.size()) +
                 " keypoints");
  CheckInput(radii_mm.empty() || radii_mm.size() == keypoints.size(), "MakeIkTargets",
             std::to_string(radii_mm.size()) + " radii for " + std::to_string(keypoints.size()) + " keypoints");
  targets.resize(observations.size());
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const KeypointObservation& observation = observations[i];
    CheckInput(observation.uv.allFinite(), "MakeIkTargets", "observation " + std::to_string(i) + " is not finite");
    CheckInput(std::isfinite(observation.confidence) && observation.confidence >= 0, "MakeIkTargets",
               "observation " + std::to_string(i) + " has a negative or non-finite confidence");
    IkTarget& target = targets[i];
    target.keypoint = keypoints[i];
    target.confidence = observation.confidence;
    const std::optional<double> d = LookUpDepth(depth, camera, observation.uv, hand_depth_mm, options, mask);
    target.has_depth = d.has_value();
    const double offset =
        options.surface_offset_mm + (radii_mm.empty() ? 0.0 : options.radius_offset_factor * radii_mm[i]);
    target.uvd = Eigen::Vector3d(observation.uv.x(), observation.uv.y(), d ? *d + offset : 0.0);
  }
}

}  // namespace handpose
