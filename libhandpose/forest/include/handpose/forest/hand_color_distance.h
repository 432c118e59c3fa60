// How far each pixel's colour is from the paint on the hands, in HSV: the paper labelled its training
// set by painting the hands red and thresholding an HSV distance to that red. Hue and saturation
// carry the paint; value (brightness) follows the shading and is only required to be high enough for
// the hue to mean something.
#pragma once

#include <opencv2/core/mat.hpp>

namespace handpose {

struct HandColorOptions {
  // The paint's colour, 8-bit R, G, B (a saturated red by default).
  cv::Vec3b reference_rgb{200, 30, 30};
  // Hue difference (degrees, the short way round the circle) that counts as distance 1.
  float hue_tolerance_deg = 18;
  // Saturation shortfall below the reference's (0-1 scale) that counts as distance 1; pixels more
  // saturated than the reference are not penalised.
  float saturation_tolerance = 0.4f;
  // Pixels darker than this value (V of HSV, 0-1) have no meaningful hue: distance infinity.
  float min_value = 0.12f;

  void Check() const;
};

// rgb: CV_8UC3 in R, G, B order, non-empty. Returns CV_32FC1: sqrt((dh / hue_tolerance)^2 +
// (ds / saturation_tolerance)^2), 0 at the reference colour and 1 at the tolerance; +infinity for
// pixels darker than min_value.
cv::Mat HandColorDistance(const cv::Mat& rgb, const HandColorOptions& options = {});

}  // namespace handpose
