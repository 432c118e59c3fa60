#include "handpose/fit/hand_visibility.h"

#include <cstdint>

#include "handpose/core/error.h"

namespace handpose {

double HandVisibility::HiddenFraction() const {
  return model_pixels > 0 ? static_cast<double>(hidden_pixels) / model_pixels : 0.0;
}

HandVisibility& HandVisibility::operator+=(const HandVisibility& other) {
  model_pixels += other.model_pixels;
  hidden_pixels += other.hidden_pixels;
  return *this;
}

HandVisibility MeasureHandVisibility(const cv::Mat& observed_depth, const cv::Mat& hand_mask,
                                     const cv::Mat& rendered_depth, double occlusion_mm) {
  CheckInput(observed_depth.type() == CV_16UC1 && rendered_depth.type() == CV_16UC1 && hand_mask.type() == CV_8UC1,
             "hand visibility", "needs CV_16UC1 observed and rendered depth and a CV_8UC1 hand mask");
  CheckInput(observed_depth.size() == hand_mask.size() && observed_depth.size() == rendered_depth.size(),
             "hand visibility", "the observed depth, hand mask and rendered depth differ in size");
  CheckInput(occlusion_mm >= 0, "hand visibility", "occlusion_mm must be >= 0");
  HandVisibility visibility;
  for (int y = 0; y < observed_depth.rows; ++y) {
    const std::uint16_t* observed = observed_depth.ptr<std::uint16_t>(y);
    const std::uint16_t* rendered = rendered_depth.ptr<std::uint16_t>(y);
    const std::uint8_t* mask = hand_mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < observed_depth.cols; ++x) {
      if (rendered[x] == 0 || observed[x] == 0) continue;
      ++visibility.model_pixels;
      if (mask[x] == 0 && observed[x] + occlusion_mm < rendered[x]) ++visibility.hidden_pixels;
    }
  }
  return visibility;
}

}  // namespace handpose
