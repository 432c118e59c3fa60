// The point the ConvNet's crop is centred on (paper section 5: the crop is taken around the hand
// pixels the forest found): the centroid, in (u, v, d), of the mask's pixels whose depth lies within a
// band around their median depth. The band drops stray mask pixels on the background or the body,
// whose depth would pull a plain centroid off the hand.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

namespace handpose {

struct HandCenterOptions {
  // Pixels farther than this from the median depth of the mask (mm) are left out.
  double depth_band_mm = 150;
  // Fewer mask pixels than this (after the band) means no hand.
  int min_pixels = 100;

  void Check() const;
};

// Keeps its depth histogram between frames, so that tracking does not allocate per frame.
class HandCenterFinder {
 public:
  explicit HandCenterFinder(const HandCenterOptions& options = {});

  // mask: CV_8UC1, non-zero = hand; depth: CV_16UC1 mm. Returns (u, v, d) or nullopt without a hand.
  std::optional<Eigen::Vector3d> Find(const cv::Mat& mask, const cv::Mat& depth);

 private:
  HandCenterOptions options_;
  std::vector<std::uint32_t> histogram_;  // pixels per millimetre of depth
};

}  // namespace handpose
