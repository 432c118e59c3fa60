#include "handpose/convnet/preprocess_hand.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "handpose/core/depth_image.h"
#include "handpose/core/error.h"

namespace handpose {

cv::Mat LocalContrastNormalize(const cv::Mat& image, const PreprocessOptions& options) {
  CheckInput(image.type() == CV_32FC1 && !image.empty(), "local contrast normalisation", "needs a CV_32FC1 image");
  const cv::Size kernel(options.lcn_kernel, options.lcn_kernel);
  cv::Mat mean, centred, variance, deviation;
  cv::GaussianBlur(image, mean, kernel, options.lcn_sigma, options.lcn_sigma, cv::BORDER_REPLICATE);
  centred = image - mean;
  cv::GaussianBlur(centred.mul(centred), variance, kernel, options.lcn_sigma, options.lcn_sigma, cv::BORDER_REPLICATE);
  cv::sqrt(cv::max(variance, 0.0), deviation);
  const double floor = std::max(cv::mean(deviation)[0], options.lcn_epsilon);
  cv::Mat divisor = cv::max(deviation, floor);
  return centred / divisor;
}

cv::Mat CropNormalizedDepth(const cv::Mat& depth, const HandCrop& crop, const PreprocessOptions& options) {
  CheckDepthImage(depth, "preprocessing");
  options.Check();
  CheckInput(crop.size == options.input_size && crop.side_px > 0 && crop.center_depth_mm > 0, "preprocessing",
             "the crop does not match the options");
  // Integer region of the image under the window (one pixel of margin for the interpolation).
  const Eigen::Vector2d first = crop.CropToImage({-0.5, -0.5}),
                        last = crop.CropToImage({crop.size - 0.5, crop.size - 0.5});
  const int u0 = static_cast<int>(std::floor(first.x())) - 1, v0 = static_cast<int>(std::floor(first.y())) - 1;
  const int u1 = static_cast<int>(std::ceil(last.x())) + 1, v1 = static_cast<int>(std::ceil(last.y())) + 1;
  cv::Mat normalised(v1 - v0 + 1, u1 - u0 + 1, CV_32FC1, cv::Scalar(1.0f));
  const double near = crop.center_depth_mm - 0.5 * options.depth_window_mm;
  const auto inverse_window = static_cast<float>(1.0 / options.depth_window_mm);
  for (int v = std::max(v0, 0); v <= std::min(v1, depth.rows - 1); ++v) {
    const auto* row = depth.ptr<std::uint16_t>(v);
    auto* out = normalised.ptr<float>(v - v0);
    for (int u = std::max(u0, 0); u <= std::min(u1, depth.cols - 1); ++u) {
      if (row[u] == 0) continue;
      const float value = static_cast<float>(row[u] - near) * inverse_window;
      out[u - u0] = std::clamp(value, 0.0f, 1.0f);
    }
  }
  // Crop pixel (x, y) samples region position (u(x) - u0, v(y) - v0): an affine map, inverted.
  const double scale = crop.side_px / crop.size;
  const Eigen::Vector2d origin = crop.CropToImage({0, 0});
  const cv::Matx23d crop_to_region(scale, 0, origin.x() - u0, 0, scale, origin.y() - v0);
  cv::Mat result;
  cv::warpAffine(normalised, result, crop_to_region, cv::Size(crop.size, crop.size),
                 cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar(1.0f));
  return result;
}

std::vector<cv::Mat> MakeInputPyramid(const cv::Mat& normalized_crop, const PreprocessOptions& options) {
  options.Check();
  CheckInput(normalized_crop.type() == CV_32FC1 && normalized_crop.rows == options.input_size &&
                 normalized_crop.cols == options.input_size,
             "preprocessing", "the crop must be CV_32FC1 of input_size^2");
  std::vector<cv::Mat> pyramid;
  cv::Mat level = normalized_crop;
  for (int l = 0; l < options.levels; ++l) {
    if (l > 0) {
      cv::Mat half;
      cv::resize(level, half, cv::Size(level.cols / 2, level.rows / 2), 0, 0, cv::INTER_AREA);
      level = half;
    }
    pyramid.push_back(LocalContrastNormalize(level, options));
  }
  return pyramid;
}

HandInput PreprocessHand(const cv::Mat& depth, const CameraIntrinsics& camera, const Eigen::Vector3d& center_uvd,
                         const PreprocessOptions& options) {
  HandInput input;
  input.crop = MakeHandCrop(camera, center_uvd, options);
  input.pyramid = MakeInputPyramid(CropNormalizedDepth(depth, input.crop, options), options);
  return input;
}

}  // namespace handpose
