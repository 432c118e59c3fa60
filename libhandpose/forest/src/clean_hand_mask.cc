#include "handpose/forest/clean_hand_mask.h"

#include <algorithm>
#include <cstdlib>

#include "handpose/core/depth_image.h"
#include "handpose/core/error.h"
#include "handpose/forest/keep_largest_blobs.h"
#include "handpose/forest/median_filter_mask.h"

namespace handpose {
namespace {

// `image` itself when its rows lie back to back, else a continuous copy in `copy`.
const cv::Mat& Continuous(const cv::Mat& image, cv::Mat& copy) {
  if (image.isContinuous()) return image;
  image.copyTo(copy);
  return copy;
}

}  // namespace

void HandMaskOptions::Check() const {
  CheckInput(threshold > 0 && threshold < 1, "HandMaskOptions", "threshold must lie in (0, 1)");
  CheckInput(median_size >= 1 && median_size <= 255 && median_size % 2 == 1, "HandMaskOptions",
             "median_size must be odd and in [1, 255]");
  CheckInput(max_blobs >= 1 && min_blob_pixels >= 0, "HandMaskOptions", "max_blobs must be >= 1, min_blob_pixels >= 0");
  CheckInput(flood_depth_step_mm >= 0 && flood_threshold >= 0 && flood_threshold <= threshold, "HandMaskOptions",
             "the flood fill needs a step >= 0 and a threshold in [0, threshold]");
  CheckInput(flood_max_steps >= -1, "HandMaskOptions", "flood_max_steps must be >= -1 (-1: unbounded)");
  CheckInput(join_max_steps >= -1, "HandMaskOptions", "join_max_steps must be >= -1 (-1: unbounded)");
}

// mask_ = P > threshold at pixels with depth, median filtered; moderate_ = P >= flood_threshold.
void HandMaskCleaner::ThresholdAndFilter(const cv::Mat& probability, const cv::Mat& depth, const HandMaskOptions& options) {
  thresholded_.create(depth.size(), CV_8UC1);
  moderate_.create(depth.size(), CV_8UC1);
  const auto* p = probability.ptr<float>();
  const auto* d = depth.ptr<std::uint16_t>();
  auto* thresholded = thresholded_.ptr<std::uint8_t>();
  auto* moderate = moderate_.ptr<std::uint8_t>();
  const float threshold = options.threshold, flood_threshold = options.flood_threshold;
  for (std::size_t i = 0, n = depth.total(); i < n; ++i) {  // without branches, so that it vectorises
    thresholded[i] = static_cast<std::uint8_t>(-static_cast<int>((p[i] > threshold) & (d[i] > 0)));
    moderate[i] = static_cast<std::uint8_t>(-static_cast<int>(p[i] >= flood_threshold));
  }
  if (options.median_size == 1) {
    thresholded_.copyTo(mask_);
  } else {
    MedianFilterMask(thresholded_, options.median_size, mask_, median_buffers_);
  }
}

// fill_ = the kept pixels (0 steps), then breadth first every pixel a 4-neighbour step from a reached
// one that has a reading, a moderate P(hand), and a depth within the step of that neighbour's, up to
// max_steps (-1: unbounded). Breadth first, each pixel's steps are its geodesic distance from the kept
// pixels, so the pixels within any smaller bound are a prefix of fill_. reached_ marks them all.
void HandMaskCleaner::FillFromKept(const cv::Mat& depth, const HandMaskOptions& options, int max_steps) {
  const int width = depth.cols, height = depth.rows;
  reached_.create(depth.size(), CV_8UC1);
  const auto* kept = kept_.ptr<std::uint8_t>();
  auto* reached = reached_.ptr<std::uint8_t>();
  fill_.clear();
  for (std::int32_t i = 0, n = static_cast<std::int32_t>(depth.total()); i < n; ++i) {
    reached[i] = kept[i];
    if (kept[i]) fill_.push_back({i, 0});
  }
  const auto* d = depth.ptr<std::uint16_t>();
  const auto* moderate = moderate_.ptr<std::uint8_t>();
  const float step_mm = options.flood_depth_step_mm;
  auto visit = [&](std::int32_t from, std::int32_t to, std::int32_t steps) {
    if (reached[to] || !moderate[to] || d[to] == 0 || std::abs(static_cast<float>(d[to]) - static_cast<float>(d[from])) >= step_mm) {
      return;
    }
    reached[to] = 255;
    fill_.push_back({to, steps});
  };
  for (std::size_t head = 0; head < fill_.size(); ++head) {
    const Reached p = fill_[head];
    const std::int32_t next = p.steps + 1;
    if ((max_steps >= 0 && next > max_steps) || d[p.index] == 0) continue;
    const int u = p.index % width, v = p.index / width;
    if (u + 1 < width) visit(p.index, p.index + 1, next);
    if (u > 0) visit(p.index, p.index - 1, next);
    if (v + 1 < height) visit(p.index, p.index + width, next);
    if (v > 0) visit(p.index, p.index - width, next);
  }
}

// Adds to kept_ every 8-connected blob of mask_ that the fill reached within join_max_steps (-1: any
// distance), whole. Returns whether any joined.
bool HandMaskCleaner::JoinLinkedBlobs(int join_max_steps) {
  const int width = mask_.cols, height = mask_.rows;
  const auto* mask = mask_.ptr<std::uint8_t>();
  auto* kept = kept_.ptr<std::uint8_t>();
  bool joined = false;
  for (const Reached& r : fill_) {
    if (join_max_steps >= 0 && r.steps > join_max_steps) break;
    if (!mask[r.index] || kept[r.index]) continue;
    joined = true;
    kept[r.index] = 255;
    blob_queue_.assign(1, r.index);
    while (!blob_queue_.empty()) {
      const std::int32_t i = blob_queue_.back();
      blob_queue_.pop_back();
      const int u = i % width, v = i / width;
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          if (u + du < 0 || u + du >= width || v + dv < 0 || v + dv >= height) continue;
          const std::int32_t j = i + dv * width + du;
          if (mask[j] && !kept[j]) {
            kept[j] = 255;
            blob_queue_.push_back(j);
          }
        }
      }
    }
  }
  return joined;
}

const cv::Mat& HandMaskCleaner::Clean(const cv::Mat& probability_in, const cv::Mat& depth_in, const HandMaskOptions& options,
                                      const BlobRegion* region) {
  options.Check();
  CheckDepthImage(depth_in, "CleanHandMask");
  CheckInput(probability_in.type() == CV_32FC1 && probability_in.size() == depth_in.size(), "CleanHandMask",
             "probability must be CV_32FC1 of the depth's size");
  const cv::Mat& depth = Continuous(depth_in, depth_);
  const cv::Mat& probability = Continuous(probability_in, probability_);
  ThresholdAndFilter(probability, depth, options);
  KeepLargestBlobs(mask_, options.max_blobs, options.min_blob_pixels, kept_, blob_buffers_, region);

  // One fill to the farther of the two reaches serves both: the confident blobs it reaches within
  // join_max_steps join the kept ones (then the fill is made again from them), and its pixels within
  // flood_max_steps are the mask.
  const bool unbounded = options.flood_max_steps < 0 || options.join_max_steps < 0;
  FillFromKept(depth, options, unbounded ? -1 : std::max(options.flood_max_steps, options.join_max_steps));
  if (options.join_max_steps != 0 && JoinLinkedBlobs(options.join_max_steps)) {
    FillFromKept(depth, options, options.flood_max_steps);
  }
  result_.create(depth.size(), CV_8UC1);
  result_.setTo(0);
  auto* result = result_.ptr<std::uint8_t>();
  for (const Reached& r : fill_) {
    if (options.flood_max_steps >= 0 && r.steps > options.flood_max_steps) break;
    result[r.index] = 255;
  }
  return result_;
}

cv::Mat CleanHandMask(const cv::Mat& probability, const cv::Mat& depth, const HandMaskOptions& options) {
  HandMaskCleaner cleaner;
  return cleaner.Clean(probability, depth, options);
}

}  // namespace handpose
