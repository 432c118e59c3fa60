#include "handpose/forest/hand_color_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"

namespace handpose {

void HandColorOptions::Check() const {
  CheckInput(std::isfinite(hue_tolerance_deg) && hue_tolerance_deg > 0 && hue_tolerance_deg <= 180, "HandColorOptions",
             "hue_tolerance_deg must lie in (0, 180]");
  CheckInput(std::isfinite(saturation_tolerance) && saturation_tolerance > 0, "HandColorOptions",
             "saturation_tolerance must be positive");
  CheckInput(std::isfinite(min_value) && min_value >= 0 && min_value < 1, "HandColorOptions", "min_value must lie in [0, 1)");
  const int low = std::min({reference_rgb[0], reference_rgb[1], reference_rgb[2]});
  const int high = std::max({reference_rgb[0], reference_rgb[1], reference_rgb[2]});
  CheckInput(high > 0 && high - low >= 0.2 * high, "HandColorOptions",
             "the reference colour must be saturated (a grey has no hue to match)");
}

cv::Mat HandColorDistance(const cv::Mat& rgb, const HandColorOptions& options) {
  options.Check();
  CheckInput(!rgb.empty(), "HandColorDistance", "the colour image is empty");
  CheckInput(rgb.type() == CV_8UC3, "HandColorDistance", "the colour image must be 8-bit RGB (CV_8UC3)");
  // Float HSV: H in degrees [0, 360), S and V in [0, 1].
  cv::Mat scaled, hsv;
  rgb.convertTo(scaled, CV_32FC3, 1.0 / 255);
  cv::cvtColor(scaled, hsv, cv::COLOR_RGB2HSV);
  cv::Mat reference_pixel(1, 1, CV_8UC3, cv::Scalar(options.reference_rgb[0], options.reference_rgb[1], options.reference_rgb[2]));
  cv::Mat reference_scaled, reference_hsv;
  reference_pixel.convertTo(reference_scaled, CV_32FC3, 1.0 / 255);
  cv::cvtColor(reference_scaled, reference_hsv, cv::COLOR_RGB2HSV);
  const cv::Vec3f reference = reference_hsv.at<cv::Vec3f>(0, 0);

  cv::Mat distance(rgb.size(), CV_32FC1);
  for (int v = 0; v < rgb.rows; ++v) {
    const cv::Vec3f* in = hsv.ptr<cv::Vec3f>(v);
    float* out = distance.ptr<float>(v);
    for (int u = 0; u < rgb.cols; ++u) {
      const cv::Vec3f& p = in[u];
      if (p[2] < options.min_value) {
        out[u] = std::numeric_limits<float>::infinity();
        continue;
      }
      float dh = std::abs(p[0] - reference[0]);
      dh = std::min(dh, 360 - dh) / options.hue_tolerance_deg;
      const float ds = std::max(0.0f, reference[1] - p[1]) / options.saturation_tolerance;
      out[u] = std::sqrt(dh * dh + ds * ds);
    }
  }
  return distance;
}

}  // namespace handpose
