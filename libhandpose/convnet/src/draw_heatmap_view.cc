#include "handpose/convnet/draw_heatmap_view.h"

#include <string>

#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"

namespace handpose {

void HeatmapViewOptions::Check() const {
  CheckInput(enlargement >= 1 && enlargement <= 32, "HeatmapViewOptions", "enlargement must be in [1, 32]");
}

cv::Mat DrawHeatmapView(const cv::Mat& crop_depth, std::span<const Eigen::Vector2d> truth_uv,
                        std::span<const Eigen::Vector2d> predicted_uv, int heatmap_size,
                        const HeatmapViewOptions& options) {
  options.Check();
  CheckInput(crop_depth.type() == CV_32FC1 && crop_depth.rows == crop_depth.cols && !crop_depth.empty(),
             "DrawHeatmapView", "the crop must be a non-empty square CV_32FC1 image");
  CheckInput(truth_uv.size() == predicted_uv.size(), "DrawHeatmapView",
             "as many predicted keypoints as true ones are needed");
  CheckInput(heatmap_size > 0, "DrawHeatmapView", "the heat-map size must be positive");
  cv::Mat grey;
  crop_depth.convertTo(grey, CV_8U, 255.0);
  cv::Mat large;
  cv::resize(grey, large, cv::Size(), options.enlargement, options.enlargement, cv::INTER_NEAREST);
  cv::Mat picture;
  cv::cvtColor(large, picture, cv::COLOR_GRAY2BGR);
  // Heat-map pixel x covers picture pixels [x, x + 1) * cell with cell = picture side / heatmap_size,
  // so its centre lies at (x + 0.5) * cell.
  const double cell = static_cast<double>(picture.cols) / heatmap_size;
  const auto to_picture = [&](const Eigen::Vector2d& uv) {
    return cv::Point2d((uv.x() + 0.5) * cell, (uv.y() + 0.5) * cell);
  };
  for (std::size_t k = 0; k < truth_uv.size(); ++k) {
    const cv::Point2d truth = to_picture(truth_uv[k]), predicted = to_picture(predicted_uv[k]);
    cv::line(picture, truth, predicted, cv::Scalar(0, 220, 255), 1, cv::LINE_AA);
    cv::circle(picture, truth, 3, cv::Scalar(40, 200, 40), -1, cv::LINE_AA);
    cv::circle(picture, predicted, 3, cv::Scalar(40, 40, 230), -1, cv::LINE_AA);
    if (options.label_keypoints) {
      cv::putText(picture, std::to_string(k), truth + cv::Point2d(4, -4), cv::FONT_HERSHEY_PLAIN, 0.8,
                  cv::Scalar(40, 160, 40), 1, cv::LINE_AA);
    }
  }
  return picture;
}

}  // namespace handpose
