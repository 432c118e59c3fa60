#include "handpose/forest/clean_hand_mask.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "handpose/core/depth_image.h"
#include "handpose/core/error.h"

namespace handpose {

void HandMaskOptions::Check() const {
  CheckInput(threshold > 0 && threshold < 1, "HandMaskOptions", "threshold must lie in (0, 1)");
  CheckInput(median_size >= 1 && median_size % 2 == 1, "HandMaskOptions", "median_size must be odd and positive");
  CheckInput(max_blobs >= 1 && min_blob_pixels >= 0, "HandMaskOptions", "max_blobs must be >= 1, min_blob_pixels >= 0");
  CheckInput(flood_depth_step_mm >= 0 && flood_threshold >= 0 && flood_threshold <= threshold, "HandMaskOptions",
             "the flood fill needs a step >= 0 and a threshold in [0, threshold]");
}

cv::Mat CleanHandMask(const cv::Mat& probability, const cv::Mat& depth, const HandMaskOptions& options) {
  options.Check();
  CheckDepthImage(depth, "CleanHandMask");
  CheckInput(probability.type() == CV_32FC1 && probability.size() == depth.size(), "CleanHandMask",
             "probability must be CV_32FC1 of the depth's size");
  cv::Mat mask = (probability > options.threshold) & (depth > 0);
  if (options.median_size > 1) cv::medianBlur(mask, mask, options.median_size);

  // The largest blobs.
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<int> blobs(static_cast<std::size_t>(std::max(0, count - 1)));
  std::iota(blobs.begin(), blobs.end(), 1);
  std::stable_sort(blobs.begin(), blobs.end(), [&](int a, int b) {
    return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA);
  });
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(count), 0);
  for (std::size_t i = 0; i < blobs.size() && i < static_cast<std::size_t>(options.max_blobs); ++i) {
    if (stats.at<int>(blobs[i], cv::CC_STAT_AREA) >= options.min_blob_pixels) keep[static_cast<std::size_t>(blobs[i])] = 1;
  }
  cv::Mat cleaned(mask.size(), CV_8UC1, cv::Scalar(0));
  std::vector<cv::Point> queue;
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) {
      if (keep[static_cast<std::size_t>(labels.at<int>(v, u))]) {
        cleaned.at<std::uint8_t>(v, u) = 255;
        queue.emplace_back(u, v);
      }
    }
  }
  // Depth-sensitive flood fill from the kept pixels (breadth first).
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const cv::Point p = queue[head];
    const float d = depth.at<std::uint16_t>(p);
    for (const cv::Point step : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
      const cv::Point q = p + step;
      if (q.x < 0 || q.y < 0 || q.x >= mask.cols || q.y >= mask.rows || cleaned.at<std::uint8_t>(q)) continue;
      const float dq = depth.at<std::uint16_t>(q);
      if (dq == 0 || std::abs(dq - d) >= options.flood_depth_step_mm || probability.at<float>(q) < options.flood_threshold) continue;
      cleaned.at<std::uint8_t>(q) = 255;
      queue.push_back(q);
    }
  }
  return cleaned;
}

}  // namespace handpose
