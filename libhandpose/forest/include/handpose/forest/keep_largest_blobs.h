// Connected components of a mask, keeping the largest: the paper's blob detection that removes the
// small false-positive clusters a per-pixel classifier (the forest, or a colour threshold) leaves.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace handpose {

// mask: CV_8UC1, non-zero = set. Returns CV_8UC1 with 255 on the max_blobs largest 8-connected
// components of at least min_blob_pixels pixels (ties keep the lower label, i.e. the first in raster
// order), 0 elsewhere.
cv::Mat KeepLargestBlobs(const cv::Mat& mask, int max_blobs, int min_blob_pixels);

// Where a tracker expects the hand: the previous frame's mask centre and how far (pixels) the hand can
// have moved since. Blobs whose centroid lies farther than radius_px from center are passed over
// while a blob of at least min_blob_pixels lies within it; with none within, the largest are kept as
// without a region (the hand left it, or the tracker followed the wrong blob), unless the region is
// strict: then none is (a tracker of several hands, whose track must not take another hand's blob).
struct BlobRegion {
  cv::Point2d center;
  double radius_px = 0;
  bool strict = false;
};

// What the components are found and sorted in.
struct BlobBuffers {
  cv::Mat labels, stats, centroids;  // cv::connectedComponentsWithStats's outputs
  std::vector<int> by_size;          // labels, largest blob first
  std::vector<std::uint8_t> keep;    // per label: 255 = kept
};

// The same into `kept`, which with the buffers is reused when it already has the right size and type;
// with a region, the largest blobs within it (above).
void KeepLargestBlobs(const cv::Mat& mask, int max_blobs, int min_blob_pixels, cv::Mat& kept, BlobBuffers& buffers,
                      const BlobRegion* region = nullptr);

}  // namespace handpose
