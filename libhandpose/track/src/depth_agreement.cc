#include "handpose/track/depth_agreement.h"

#include <cmath>
#include <cstdint>
#include <string>

#include "handpose/core/error.h"

namespace handpose {

void DepthAgreementOptions::Check() const {
  CheckInput(std::isfinite(tolerance_mm) && tolerance_mm > 0, "DepthAgreementOptions", "tolerance_mm must be > 0");
}

nlohmann::json DepthAgreement::ToJson(const DepthAgreementOptions& options) const {
  const std::string within = "within_" + std::to_string(static_cast<long>(std::lround(options.tolerance_mm))) + "mm";
  return {{"mask_pixels", mask_pixels},
          {within, within_tolerance},
          {"mean_abs_difference_mm", mean_abs_difference_mm},
          {"silhouette_iou", silhouette_iou}};
}

void CheckDepthAgreementImages(const cv::Mat& depth, const cv::Mat& mask, const cv::Mat& rendered,
                               const char* context) {
  CheckInput(depth.type() == CV_16UC1 && mask.type() == CV_8UC1 && rendered.type() == CV_32FC1, context,
             "needs CV_16UC1 depth, a CV_8UC1 mask and CV_32FC1 rendered depth");
  CheckInput(depth.size() == mask.size() && depth.size() == rendered.size(), context,
             "the depth, the mask and the rendered depth differ in size");
}

DepthAgreement MeasureDepthAgreement(const cv::Mat& depth, const cv::Mat& mask, const cv::Mat& rendered,
                                     const DepthAgreementOptions& options) {
  options.Check();
  CheckDepthAgreementImages(depth, mask, rendered, "MeasureDepthAgreement");
  std::int64_t with_reading = 0, within = 0, covered = 0, both = 0, either = 0;
  double difference_sum = 0;
  for (int y = 0; y < depth.rows; ++y) {
    const std::uint16_t* observed = depth.ptr<std::uint16_t>(y);
    const std::uint8_t* hand = mask.ptr<std::uint8_t>(y);
    const float* model = rendered.ptr<float>(y);
    for (int x = 0; x < depth.cols; ++x) {
      const bool in_mask = hand[x] != 0, in_model = model[x] > 0;
      both += in_mask && in_model;
      either += in_mask || in_model;
      if (!in_mask || observed[x] == 0) continue;
      ++with_reading;
      if (!in_model) continue;
      const double difference = std::abs(static_cast<double>(observed[x]) - model[x]);
      ++covered;
      difference_sum += difference;
      within += difference <= options.tolerance_mm;
    }
  }
  DepthAgreement agreement;
  agreement.mask_pixels = static_cast<int>(with_reading);
  if (with_reading > 0) agreement.within_tolerance = static_cast<double>(within) / static_cast<double>(with_reading);
  if (covered > 0) agreement.mean_abs_difference_mm = difference_sum / static_cast<double>(covered);
  if (either > 0) agreement.silhouette_iou = static_cast<double>(both) / static_cast<double>(either);
  return agreement;
}

}  // namespace handpose
