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

void KeepLargestBlobs(const cv::Mat& mask, int max_blobs, int min_blob_pixels, cv::Mat& kept, BlobBuffers& buffers,
                      const BlobRegion* region) {
  CheckInput(mask.type() == CV_8UC1 && !mask.empty(), "KeepLargestBlobs", "the mask must be a non-empty CV_8UC1 image");
  CheckInput(max_blobs >= 1 && min_blob_pixels >= 0, "KeepLargestBlobs", "max_blobs must be >= 1, min_blob_pixels >= 0");
  CheckInput(region == nullptr || region->radius_px >= 0, "KeepLargestBlobs", "the region's radius must be >= 0");
  const int count = cv::connectedComponentsWithStats(mask, buffers.labels, buffers.stats, buffers.centroids, 8, CV_32S);
  const cv::Mat& stats = buffers.stats;
  auto area = [&](int label) { return stats.at<int>(label, cv::CC_STAT_AREA); };
  buffers.by_size.resize(static_cast<std::size_t>(std::max(0, count - 1)));
  std::iota(buffers.by_size.begin(), buffers.by_size.end(), 1);
  std::stable_sort(buffers.by_size.begin(), buffers.by_size.end(), [&](int a, int b) { return area(a) > area(b); });
  if (region != nullptr) {
    auto within = [&](int label) {
      const cv::Point2d centroid(buffers.centroids.at<double>(label, 0), buffers.centroids.at<double>(label, 1));
      return area(label) >= min_blob_pixels && cv::norm(centroid - region->center) <= region->radius_px;
    };
    // Only the blobs within the region, still largest first; with none within, all of them (none
    // for a strict region).
    if (region->strict || std::any_of(buffers.by_size.begin(), buffers.by_size.end(), within)) {
      std::erase_if(buffers.by_size, [&](int label) { return !within(label); });
    }
  }
  buffers.keep.assign(static_cast<std::size_t>(count), 0);
  for (std::size_t i = 0; i < buffers.by_size.size() && i < static_cast<std::size_t>(max_blobs); ++i) {
    const int label = buffers.by_size[i];
    if (area(label) >= min_blob_pixels) buffers.keep[static_cast<std::size_t>(label)] = 255;
  }
  kept.create(mask.size(), CV_8UC1);
  for (int v = 0; v < mask.rows; ++v) {
    const int* label = buffers.labels.ptr<int>(v);
    std::uint8_t* out = kept.ptr<std::uint8_t>(v);
    for (int u = 0; u < mask.cols; ++u) out[u] = buffers.keep[static_cast<std::size_t>(label[u])];
  }
}

}  // namespace handpose
