#include "handpose/forest/label_hand_from_color.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "handpose/core/depth_image.h"
#include "handpose/core/error.h"
#include "handpose/forest/flood_fill_depth.h"
#include "handpose/forest/keep_largest_blobs.h"
#include "handpose/forest/median_filter_mask.h"

namespace handpose {
namespace {

// cv::grabCut seeds its colour models' k-means from OpenCV's per-thread generator; this fixed state,
// set for the call and restored after it, makes a label a function of its inputs alone.
constexpr std::uint64_t kGrabCutRngState = 0x5eed0f1abe15ULL;

// cv::grabCut fits 5-component colour models with k-means; fewer samples of a class than this and the
// cut is skipped (the colour mask stands).
constexpr int kGrabCutMinSamples = 10;

// Median of the depths (non-zero) under the mask; 0 when there are none.
float MedianDepth(const cv::Mat& depth, const cv::Mat& mask) {
  std::vector<std::uint16_t> values;
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const std::uint16_t d = depth.at<std::uint16_t>(v, u);
      if (d > 0 && mask.at<std::uint8_t>(v, u)) values.push_back(d);
    }
  }
  if (values.empty()) return 0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// The median depth of the nearest 8-connected blob of `color` with at least min_pixels pixels (the
// largest blob when none is that big), measured over its `definite` pixels where it has some with
// depth; 0 when no blob has depth. The painted hands are the nearest red thing of a capture; a red
// object across the room may well look bigger.
float NearestBlobDepth(const cv::Mat& color, const cv::Mat& definite, const cv::Mat& depth, int min_pixels) {
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(color, labels, stats, centroids, 8, CV_32S);
  int largest = 0;
  for (int label = 1; label < count; ++label) {
    if (largest == 0 || stats.at<int>(label, cv::CC_STAT_AREA) > stats.at<int>(largest, cv::CC_STAT_AREA)) largest = label;
  }
  float nearest = 0;
  for (int label = 1; label < count; ++label) {
    if (label != largest && stats.at<int>(label, cv::CC_STAT_AREA) < min_pixels) continue;
    const cv::Mat blob = labels == label;
    float d = MedianDepth(depth, blob & definite);
    if (d == 0) d = MedianDepth(depth, blob);
    if (d > 0 && (nearest == 0 || d < nearest)) nearest = d;
  }
  return nearest;
}

// 255 where a 4-neighbour with a reading differs in depth by step_mm or more.
cv::Mat DepthEdges(const cv::Mat& depth, float step_mm) {
  cv::Mat edges(depth.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float d = depth.at<std::uint16_t>(v, u);
      if (d == 0) continue;
      for (const cv::Point step : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
        const cv::Point q(u + step.x, v + step.y);
        if (q.x < 0 || q.y < 0 || q.x >= depth.cols || q.y >= depth.rows) continue;
        const float dq = depth.at<std::uint16_t>(q);
        if (dq > 0 && std::abs(dq - d) >= step_mm) {
          edges.at<std::uint8_t>(v, u) = 255;
          break;
        }
      }
    }
  }
  return edges;
}

cv::Mat Disc(int radius) { return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1)); }

// The graph cut's image: R, G and depth relative to the hand's (128 +- 127 over the band; no
// reading = 255), or R, G, B.
cv::Mat GrabCutImage(const cv::Mat& rgb, const cv::Mat& depth, float hand_depth, const HandLabelOptions& options) {
  cv::Mat image = rgb.clone();
  if (!options.grabcut_depth_channel) return image;
  for (int v = 0; v < rgb.rows; ++v) {
    for (int u = 0; u < rgb.cols; ++u) {
      const float d = depth.at<std::uint16_t>(v, u);
      const float relative = d > 0 ? 128 + (d - hand_depth) * 127 / options.depth_band_mm : 255;
      image.at<cv::Vec3b>(v, u)[2] = cv::saturate_cast<std::uint8_t>(relative);
    }
  }
  return image;
}

}  // namespace

void HandLabelOptions::Check() const {
  color.Check();
  CheckInput(median_size >= 1 && median_size <= 255 && median_size % 2 == 1, "HandLabelOptions",
             "median_size must be odd and in [1, 255]");
  CheckInput(std::isfinite(definite_distance) && definite_distance > 0 && definite_distance <= 1, "HandLabelOptions",
             "definite_distance must lie in (0, 1]");
  CheckInput(std::isfinite(depth_band_mm) && depth_band_mm > 0, "HandLabelOptions", "depth_band_mm must be positive");
  CheckInput(grabcut_iterations >= 0 && grabcut_margin_px >= 1, "HandLabelOptions",
             "grabcut_iterations must be >= 0 and grabcut_margin_px >= 1");
  CheckInput(std::isfinite(flood_depth_step_mm) && flood_depth_step_mm > 0 && flood_radius_px >= 0, "HandLabelOptions",
             "the flood fill needs a positive depth step and a radius >= 0");
  CheckInput(max_blobs >= 1 && min_blob_pixels >= 0, "HandLabelOptions", "max_blobs must be >= 1, min_blob_pixels >= 0");
}

cv::Mat LabelHandFromColor(const cv::Mat& rgb, const cv::Mat& depth, const HandLabelOptions& options) {
  options.Check();
  CheckDepthImage(depth, "LabelHandFromColor");
  CheckInput(!rgb.empty(), "LabelHandFromColor", "the colour image is empty");
  CheckInput(rgb.type() == CV_8UC3, "LabelHandFromColor", "the colour image must be 8-bit RGB (CV_8UC3)");
  CheckInput(rgb.size() == depth.size(), "LabelHandFromColor",
             "the colour image (" + std::to_string(rgb.cols) + "x" + std::to_string(rgb.rows) + ") and the depth image (" +
                 std::to_string(depth.cols) + "x" + std::to_string(depth.rows) + ") differ in size");
  const cv::Mat none(depth.size(), CV_8UC1, cv::Scalar(0));

  // 1. Colour.
  const cv::Mat distance = HandColorDistance(rgb, options.color);
  cv::Mat color = distance <= 1.0f;
  if (options.median_size > 1) color = MedianFilterMask(color, options.median_size);
  if (cv::countNonZero(color) == 0) return none;

  // 2. The hand's depth (of the nearest red blob, not of every red thing in view), and the band around it.
  const float hand_depth = NearestBlobDepth(color, distance <= options.definite_distance, depth, options.min_blob_pixels);
  if (hand_depth == 0) return none;
  cv::Mat depth_float;
  depth.convertTo(depth_float, CV_32F);
  const cv::Mat band = (depth > 0) & (cv::abs(depth_float - hand_depth) <= options.depth_band_mm);

  // 3. Graph cut over the colour mask's neighbourhood.
  cv::Mat cut = color & band;
  if (options.grabcut_iterations > 0) {
    cv::Mat near;
    cv::dilate(color, near, Disc(options.grabcut_margin_px));
    cv::Mat labels(depth.size(), CV_8UC1, cv::Scalar(cv::GC_BGD));
    labels.setTo(cv::GC_PR_BGD, near & band);
    labels.setTo(cv::GC_PR_FGD, color & band);
    labels.setTo(cv::GC_FGD, color & band & (distance <= options.definite_distance));
    const cv::Rect roi = cv::boundingRect(near);
    cv::Mat roi_labels = labels(roi).clone();
    const int foreground = cv::countNonZero((roi_labels == cv::GC_FGD) | (roi_labels == cv::GC_PR_FGD));
    const int background = roi_labels.rows * roi_labels.cols - foreground;
    if (foreground >= kGrabCutMinSamples && background >= kGrabCutMinSamples) {
      cv::RNG& rng = cv::theRNG();
      const std::uint64_t saved_state = rng.state;
      rng.state = kGrabCutRngState;
      cv::Mat background_model, foreground_model;
      cv::grabCut(GrabCutImage(rgb, depth, hand_depth, options)(roi), roi_labels, cv::Rect(), background_model, foreground_model,
                  options.grabcut_iterations, cv::GC_INIT_WITH_MASK);
      rng.state = saved_state;
      cut = none.clone();
      cut(roi).setTo(255, (roi_labels & 1) != 0);  // GC_FGD = 1, GC_PR_FGD = 3
      cut &= band;
    }
  }

  // 4. Depth-sensitive flood fill, at most flood_radius_px steps over the surface, from the largest
  // pieces of the cut split at depth edges.
  const cv::Mat seeds = KeepLargestBlobs(cut & ~DepthEdges(depth, options.flood_depth_step_mm), options.max_blobs,
                                         options.min_blob_pixels);
  return FloodFillDepth(seeds, depth, band, options.flood_depth_step_mm, options.flood_radius_px);
}

}  // namespace handpose
