#include "handpose/forest/keep_largest_blobs.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"

namespace handpose {

cv::Mat KeepLargestBlobs(const cv::Mat& mask, int max_blobs, int min_blob_pixels) {
  cv::Mat kept;
  BlobBuffers buffers;
  KeepLargestBlobs(mask, max_blobs, min_blob_pixels, kept, buffers);
  return kept;
}

void KeepLargestBlobs(const cv::Mat& mask, int max_blobs, int min_blob_pixels, cv::Mat& kept, BlobBuffers& buffers) {
  CheckInput(mask.type() == CV_8UC1 && !mask.empty(), "KeepLargestBlobs", "the mask must be a non-empty CV_8UC1 image");
  CheckInput(max_blobs >= 1 && min_blob_pixels >= 0, "KeepLargestBlobs", "max_blobs must be >= 1, min_blob_pixels >= 0");
  const int count = cv::connectedComponentsWithStats(mask, buffers.labels, buffers.stats, buffers.centroids, 8, CV_32S);
  const cv::Mat& stats = buffers.stats;
  buffers.by_size.resize(static_cast<std::size_t>(std::max(0, count - 1)));
  std::iota(buffers.by_size.begin(), buffers.by_size.end(), 1);
  std::stable_sort(buffers.by_size.begin(), buffers.by_size.end(), [&](int a, int b) {
    return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA);
  });
  buffers.keep.assign(static_cast<std::size_t>(count), 0);
  for (std::size_t i = 0; i < buffers.by_size.size() && i < static_cast<std::size_t>(max_blobs); ++i) {
    const int label = buffers.by_size[i];
    if (stats.at<int>(label, cv::CC_STAT_AREA) >= min_blob_pixels) buffers.keep[static_cast<std::size_t>(label)] = 255;
  }
  kept.create(mask.size(), CV_8UC1);
  for (int v = 0; v < mask.rows; ++v) {
    const int* label = buffers.labels.ptr<int>(v);
    std::uint8_t* out = kept.ptr<std::uint8_t>(v);
    for (int u = 0; u < mask.cols; ++u) out[u] = buffers.keep[static_cast<std::size_t>(label[u])];
  }
}

}  // namespace handpose
