#include "handpose/track/find_hand_center.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "handpose/core/error.h"

namespace handpose {

void HandCenterOptions::Check() const {
  CheckInput(std::isfinite(depth_band_mm) && depth_band_mm > 0, "HandCenterOptions", "depth_band_mm must be positive");
  CheckInput(min_pixels >= 1, "HandCenterOptions", "min_pixels must be >= 1");
}

HandCenterFinder::HandCenterFinder(const HandCenterOptions& options) : options_(options), histogram_(1 << 16, 0) {
  options_.Check();
}

std::optional<Eigen::Vector3d> HandCenterFinder::Find(const cv::Mat& mask, const cv::Mat& depth) {
  const HandCenterOptions& options = options_;
  CheckInput(mask.type() == CV_8UC1 && depth.type() == CV_16UC1 && mask.size() == depth.size(), "FindHandCenter",
             "mask must be CV_8UC1 and depth CV_16UC1 of the same size");
  // The median depth from a histogram in 1 mm bins: no sort, no allocation.
  std::fill(histogram_.begin(), histogram_.end(), 0u);
  std::vector<std::uint32_t>& histogram = histogram_;
  std::int64_t count = 0;
  for (int v = 0; v < mask.rows; ++v) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(v);
    const std::uint16_t* d = depth.ptr<std::uint16_t>(v);
    for (int u = 0; u < mask.cols; ++u) {
      if (m[u] != 0 && d[u] != 0) {
        ++histogram[d[u]];
        ++count;
      }
    }
  }
  if (count < options.min_pixels) return std::nullopt;
  std::int64_t seen = 0;
  int median = 0;
  while (seen + histogram[static_cast<std::size_t>(median)] <= count / 2) seen += histogram[static_cast<std::size_t>(median++)];
  const double low = median - options.depth_band_mm;
  const double high = median + options.depth_band_mm;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::int64_t kept = 0;
  for (int v = 0; v < mask.rows; ++v) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(v);
    const std::uint16_t* d = depth.ptr<std::uint16_t>(v);
    for (int u = 0; u < mask.cols; ++u) {
      if (m[u] != 0 && d[u] != 0 && d[u] >= low && d[u] <= high) {
        sum += Eigen::Vector3d(u, v, d[u]);
        ++kept;
      }
    }
  }
  if (kept < options.min_pixels) return std::nullopt;
  return Eigen::Vector3d(sum / static_cast<double>(kept));
}

}  // namespace handpose
