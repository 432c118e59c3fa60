#include "handpose/track/draw_depth_agreement.h"

#include <cmath>
#include <cstdint>

#include "handpose/core/draw_depth_preview.h"
#include "handpose/core/error.h"

namespace handpose {

cv::Mat DrawDepthAgreement(const cv::Mat& depth, const cv::Mat& mask, const cv::Mat& rendered,
                           const DepthAgreementOptions& options) {
  options.Check();
  CheckDepthAgreementImages(depth, mask, rendered, "DrawDepthAgreement");
  cv::Mat picture = DrawDepthPreview(depth, cv::Mat(), JointFrame(0, 3));
  // BGR; three quarters colour over a quarter of the depth's grey, so the depth's shape still shows.
  const cv::Vec3b explained(60, 200, 60), off(0, 150, 255), missed(40, 40, 230), outside(230, 120, 30);
  for (int y = 0; y < depth.rows; ++y) {
    const std::uint16_t* observed = depth.ptr<std::uint16_t>(y);
    const std::uint8_t* hand = mask.ptr<std::uint8_t>(y);
    const float* model = rendered.ptr<float>(y);
    cv::Vec3b* out = picture.ptr<cv::Vec3b>(y);
    for (int x = 0; x < depth.cols; ++x) {
      const bool in_mask = hand[x] != 0, in_model = model[x] > 0;
      const cv::Vec3b* colour = nullptr;
      if (in_mask && observed[x] != 0) {
        if (!in_model) {
          colour = &missed;
        } else {
          colour = std::abs(static_cast<double>(observed[x]) - model[x]) <= options.tolerance_mm ? &explained : &off;
        }
      } else if (in_model && !in_mask) {
        colour = &outside;
      }
      if (colour == nullptr) continue;
      for (int channel = 0; channel < 3; ++channel) {
        out[x][channel] = static_cast<std::uint8_t>((3 * (*colour)[channel] + out[x][channel]) / 4);
      }
    }
  }
  return picture;
}

}  // namespace handpose
