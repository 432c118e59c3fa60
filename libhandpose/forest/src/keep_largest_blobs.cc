#include "handpose/forest/keep_largest_blobs.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"

namespace handpose {

cv::Mat KeepLargestBlobs(const cv::Mat& mask, int max_blobs, int min_blob_pixels) {
  CheckInput(mask.type() == CV_8UC1 && !mask.empty(), "KeepLargestBlobs", "the mask must be a non-empty CV_8UC1 image");
  CheckInput(max_blobs >= 1 && min_blob_pixels >= 0, "KeepLargestBlobs", "max_blobs must be >= 1, min_blob_pixels >= 0");
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<int> blobs(static_cast<std::size_t>(std::max(0, count - 1)));
  std::iota(blobs.begin(), blobs.end(), 1);
  std::stable_sort(blobs.begin(), blobs.end(), [&](int a, int b) {
    return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA);
  });
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(count), 0);
  for (std::size_t i = 0; i < blobs.size() && i < static_cast<std::size_t>(max_blobs); ++i) {
    if (stats.at<int>(blobs[i], cv::CC_STAT_AREA) >= min_blob_pixels) keep[static_cast<std::size_t>(blobs[i])] = 1;
  }
  cv::Mat kept(mask.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < mask.rows; ++v) {
    const int* label = labels.ptr<int>(v);
    std::uint8_t* out = kept.ptr<std::uint8_t>(v);
    for (int u = 0; u < mask.cols; ++u) out[u] = keep[static_cast<std::size_t>(label[u])] ? 255 : 0;
  }
  return kept;
}

}  // namespace handpose
