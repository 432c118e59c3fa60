#include "handpose/convnet/augment_crop.h"

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"

namespace handpose {

void AugmentationOptions::Check() const {
  const std::string context = "AugmentationOptions";
  CheckInput(std::isfinite(max_rotation_deg) && max_rotation_deg >= 0 && max_rotation_deg <= 180, context,
             "max_rotation_deg must lie in [0, 180]");
  CheckInput(std::isfinite(min_scale) && std::isfinite(max_scale) && min_scale > 0 && min_scale <= max_scale, context,
             "needs 0 < min_scale <= max_scale");
  CheckInput(std::isfinite(max_shift_px) && max_shift_px >= 0, context, "max_shift_px must be >= 0");
}

nlohmann::json AugmentationOptions::ToJson() const {
  return {{"max_rotation_deg", max_rotation_deg},
          {"min_scale", min_scale},
          {"max_scale", max_scale},
          {"max_shift_px", max_shift_px}};
}

CropSample AugmentCrop(const CropSample& sample, const AugmentationOptions& options, Rng& rng) {
  options.Check();
  CheckInput(sample.depth.type() == CV_32FC1 && sample.depth.rows == sample.depth.cols && !sample.depth.empty(),
             "augmentation", "needs a square CV_32FC1 crop");
  const double angle = rng.Uniform(-options.max_rotation_deg, options.max_rotation_deg) * std::numbers::pi / 180;
  const double scale = rng.Uniform(options.min_scale, std::nextafter(options.max_scale, INFINITY));
  const double shift_x = rng.Uniform(-options.max_shift_px, std::nextafter(options.max_shift_px, INFINITY));
  const double shift_y = rng.Uniform(-options.max_shift_px, std::nextafter(options.max_shift_px, INFINITY));
  // p' = s R (p - c) + c + t, c the centre between the middle pixels.
  const double c = 0.5 * sample.depth.cols - 0.5;
  const double a = scale * std::cos(angle), b = scale * std::sin(angle);
  const cv::Matx23d forward(a, -b, c - a * c + b * c + shift_x, b, a, c - b * c - a * c + shift_y);
  CropSample moved;
  moved.only_heatmap = sample.only_heatmap;
  cv::warpAffine(sample.depth, moved.depth, forward, sample.depth.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                 cv::Scalar(1.0f));
  for (const Eigen::Vector2d& p : sample.keypoints) {
    moved.keypoints.emplace_back(forward(0, 0) * p.x() + forward(0, 1) * p.y() + forward(0, 2),
                                 forward(1, 0) * p.x() + forward(1, 1) * p.y() + forward(1, 2));
  }
  return moved;
}

}  // namespace handpose
