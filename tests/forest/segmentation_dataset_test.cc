#include "handpose/forest/segmentation_dataset.h"
#include "handpose/forest/clean_hand_mask.h"

#include <set>
#include <vector>

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/forest/flood_fill_depth.h"
#include "handpose/forest/keep_largest_blobs.h"
#include "handpose/forest/median_filter_mask.h"
#include "handpose/core/png_io.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

TEST(SegmentationDataset, LoadsPairsInOrderAndCountsErrorsThePapersWay) {
  testing::TempDir dir;
  for (int frame : {2, 1}) {
    cv::Mat depth(10, 10, CV_16UC1, cv::Scalar(800 + frame));
    depth.at<std::uint16_t>(0, 0) = 0;
    cv::Mat mask(10, 10, CV_8UC1, cv::Scalar(0));
    mask(cv::Rect(0, 0, 5, 10)).setTo(255);
    char name[64];
    std::snprintf(name, sizeof(name), "depth_1_%07d.png", frame);
    WriteDepthPng(dir / name, depth, DepthPngEncoding::kNyuPacked);
    std::snprintf(name, sizeof(name), "mask_1_%07d.png", frame);
    WritePng(dir / name, mask);
  }
  const std::vector<ForestTrainingImage> images = LoadSegmentationDataset(dir.path());
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[0].depth.at<std::uint16_t>(5, 5), 801) << "frame 1 first";
  // Predict the left 4 columns plus one background column: 10 hand pixels missed... per image:
  cv::Mat predicted(10, 10, CV_8UC1, cv::Scalar(0));
  predicted(cv::Rect(0, 0, 4, 10)).setTo(255);
  predicted(cv::Rect(9, 0, 1, 10)).setTo(255);
  const SegmentationErrors errors = CompareMasks(predicted, images[0].mask, images[0].depth);
  EXPECT_EQ(errors.hand_pixels, 49);       // 50 hand pixels, one without depth
  EXPECT_EQ(errors.false_negatives, 10);   // column 4
  EXPECT_EQ(errors.false_positives, 10);   // column 9
  EXPECT_NEAR(errors.ErrorRatio(), 20.0 / 49, 1e-12);
  EXPECT_DOUBLE_EQ(errors.FalsePositiveShare(), 0.5);
  EXPECT_THROW(LoadSegmentationDataset(dir / "none"), Error);
  testing::TempDir empty;
  EXPECT_THROW(LoadSegmentationDataset(empty.path()), Error);
}

}  // namespace
}  // namespace handpose

namespace handpose {
namespace {

TEST(CleanHandMask, DropsSpecksKeepsTheHandAndRecoversItsBorder) {
  cv::Mat depth(60, 80, CV_16UC1, cv::Scalar(1500));
  cv::Mat probability(60, 80, CV_32FC1, cv::Scalar(0.05));
  cv::rectangle(depth, cv::Rect(20, 15, 20, 25), cv::Scalar(700), cv::FILLED);       // the hand
  cv::rectangle(probability, cv::Rect(22, 17, 16, 21), cv::Scalar(0.9), cv::FILLED);  // found, less its border
  cv::rectangle(probability, cv::Rect(20, 15, 20, 25), cv::Scalar(0.3), 2);           // the border: weak
  probability(cv::Rect(60, 40, 2, 2)).setTo(0.95);                                    // a speck of false positive
  cv::rectangle(probability, cv::Rect(50, 5, 12, 12), cv::Scalar(0.9), cv::FILLED);  // a smaller false blob
  const cv::Mat mask = CleanHandMask(probability, depth, {0.5f, 3, 1, 20, 15, 0.2f});
  EXPECT_EQ(mask.at<std::uint8_t>(41, 61), 0) << "speck removed";
  EXPECT_EQ(mask.at<std::uint8_t>(10, 55), 0) << "only the largest blob kept";
  EXPECT_EQ(mask.at<std::uint8_t>(25, 30), 255);
  EXPECT_EQ(mask.at<std::uint8_t>(15, 20), 255) << "the border grown back by depth";
  EXPECT_EQ(mask.at<std::uint8_t>(14, 20), 0) << "not past the depth edge";
  EXPECT_EQ(cv::countNonZero(mask), 20 * 25);
  EXPECT_THROW(CleanHandMask(probability, depth, {0.5f, 4, 1, 20, 15, 0.2f}), Error);
}

TEST(CleanHandMask, WithARegionKeepsTheLargestBlobNearTheTrackedHand) {
  // A hand (20 x 20) and, beside it, a larger confident blob (a forearm seen end-on, 30 x 30).
  cv::Mat depth(80, 120, CV_16UC1, cv::Scalar(1500));
  cv::Mat probability(80, 120, CV_32FC1, cv::Scalar(0.05));
  const cv::Rect hand(10, 10, 20, 20), forearm(70, 40, 30, 30);
  for (const cv::Rect& blob : {hand, forearm}) {
    depth(blob).setTo(700);
    probability(blob).setTo(0.9);
  }
  HandMaskOptions options;
  options.min_blob_pixels = 20;
  const cv::Mat largest = CleanHandMask(probability, depth, options);
  EXPECT_EQ(largest.at<std::uint8_t>(55, 85), 255) << "without a region, the larger blob";
  EXPECT_EQ(largest.at<std::uint8_t>(20, 20), 0);

  HandMaskCleaner cleaner;
  BlobRegion near_hand{cv::Point2d(24, 22), 10};  // the hand's centroid is (19.5, 19.5)
  const cv::Mat& tracked = cleaner.Clean(probability, depth, options, &near_hand);
  EXPECT_EQ(tracked.at<std::uint8_t>(20, 20), 255) << "the blob within the region";
  EXPECT_EQ(tracked.at<std::uint8_t>(55, 85), 0);
  EXPECT_EQ(cv::countNonZero(tracked), 20 * 20);

  BlobRegion too_small{cv::Point2d(24, 22), 5};  // 5.1 px from the hand's centroid
  EXPECT_EQ(cleaner.Clean(probability, depth, options, &too_small).at<std::uint8_t>(55, 85), 255)
      << "no blob within the region: the largest, as without one";
  BlobRegion strict{cv::Point2d(24, 22), 5, true};
  EXPECT_EQ(cv::countNonZero(cleaner.Clean(probability, depth, options, &strict)), 0)
      << "no blob within a strict region: none";
  strict.radius_px = 10;
  EXPECT_EQ(cv::countNonZero(cleaner.Clean(probability, depth, options, &strict)), 20 * 20);
  options.min_blob_pixels = 500;
  EXPECT_EQ(cleaner.Clean(probability, depth, options, &near_hand).at<std::uint8_t>(55, 85), 255)
      << "a blob under min_blob_pixels does not count as within";
  BlobRegion negative{cv::Point2d(24, 22), -1};
  EXPECT_THROW(cleaner.Clean(probability, depth, options, &negative), Error);
}

TEST(CleanHandMask, TheFloodFillStopsAFewPixelsUpTheForearm) {
  // A hand (P 0.9) on a forearm of continuous depth and moderate P (0.3) running to the image's edge.
  cv::Mat depth(40, 200, CV_16UC1, cv::Scalar(1500));
  cv::Mat probability(40, 200, CV_32FC1, cv::Scalar(0.05));
  cv::rectangle(depth, cv::Rect(0, 10, 200, 20), cv::Scalar(700), cv::FILLED);
  cv::rectangle(probability, cv::Rect(0, 10, 200, 20), cv::Scalar(0.3), cv::FILLED);
  cv::rectangle(probability, cv::Rect(0, 10, 30, 20), cv::Scalar(0.9), cv::FILLED);
  HandMaskOptions options;
  options.flood_max_steps = 40;
  const cv::Mat bounded = CleanHandMask(probability, depth, options);
  EXPECT_EQ(bounded.at<std::uint8_t>(20, 30 + 39), 255);
  EXPECT_EQ(bounded.at<std::uint8_t>(20, 30 + 40), 0) << "40 steps from the hand, no farther";
  options.flood_max_steps = -1;
  EXPECT_EQ(cv::countNonZero(CleanHandMask(probability, depth, options)), 200 * 20) << "unbounded: the whole arm";
}

TEST(CleanHandMask, AConfidentBlobLinkedByModerateProbabilityJoinsTheHand) {
  // A palm (P 0.9) and a thumb (P 0.9) on one surface, the thumb's base weak (P 0.3) for 30 pixels,
  // beyond the border fill's reach; and a confident blob on the body, behind a depth edge.
  cv::Mat depth(60, 200, CV_16UC1, cv::Scalar(1500));
  cv::Mat probability(60, 200, CV_32FC1, cv::Scalar(0.05));
  cv::rectangle(depth, cv::Rect(0, 10, 120, 20), cv::Scalar(700), cv::FILLED);
  cv::rectangle(probability, cv::Rect(0, 10, 40, 20), cv::Scalar(0.9), cv::FILLED);   // the palm
  cv::rectangle(probability, cv::Rect(40, 10, 30, 20), cv::Scalar(0.3), cv::FILLED);  // the thumb's base
  cv::rectangle(probability, cv::Rect(70, 10, 20, 20), cv::Scalar(0.9), cv::FILLED);  // the thumb
  cv::rectangle(probability, cv::Rect(150, 10, 30, 20), cv::Scalar(0.9), cv::FILLED);  // on the body
  HandMaskOptions options;
  options.min_blob_pixels = 20;
  options.flood_max_steps = 5;
  options.join_max_steps = 0;
  const cv::Mat alone = CleanHandMask(probability, depth, options);
  EXPECT_EQ(alone.at<std::uint8_t>(20, 80), 0) << "without joining, the thumb is a second blob and dropped";
  EXPECT_EQ(alone.at<std::uint8_t>(20, 44), 255);
  EXPECT_EQ(alone.at<std::uint8_t>(20, 45), 0) << "the border fill stops after 5 steps";
  options.join_max_steps = 31;
  const cv::Mat joined = CleanHandMask(probability, depth, options);
  EXPECT_EQ(joined.at<std::uint8_t>(20, 80), 255) << "31 steps link the thumb to the palm";
  EXPECT_EQ(joined.at<std::uint8_t>(20, 65), 255) << "the thumb's own border fill covers its base";
  EXPECT_EQ(joined.at<std::uint8_t>(20, 55), 0) << "the weak middle of the base is not confident";
  EXPECT_EQ(joined.at<std::uint8_t>(20, 160), 0) << "the body blob is behind a depth edge";
  options.join_max_steps = 30;
  EXPECT_EQ(CleanHandMask(probability, depth, options).at<std::uint8_t>(20, 80), 0) << "30 steps do not reach it";
  options.join_max_steps = -2;
  EXPECT_THROW(CleanHandMask(probability, depth, options), Error);
}

// The clean-up written out step by step with the module's single-purpose functions, as it was
// before HandMaskCleaner fused the two fills: the cleaner must give the same masks.
cv::Mat CleanHandMaskStepByStep(const cv::Mat& probability, const cv::Mat& depth, const HandMaskOptions& options) {
  cv::Mat mask = MedianFilterMask((probability > options.threshold) & (depth > 0), options.median_size);
  const cv::Mat moderate = probability >= options.flood_threshold;
  cv::Mat kept = KeepLargestBlobs(mask, options.max_blobs, options.min_blob_pixels);
  const cv::Mat linked = FloodFillDepth(kept, depth, moderate, options.flood_depth_step_mm, options.join_max_steps);
  const cv::Mat touched = linked & mask & ~kept;
  cv::Mat labels;
  cv::connectedComponents(mask, labels, 8, CV_32S);
  std::set<int> joining;
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) {
      if (touched.at<std::uint8_t>(v, u)) joining.insert(labels.at<int>(v, u));
    }
  }
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) {
      if (joining.count(labels.at<int>(v, u))) kept.at<std::uint8_t>(v, u) = 255;
    }
  }
  return FloodFillDepth(kept, depth, moderate, options.flood_depth_step_mm, options.flood_max_steps);
}

// Blobs of random P(hand) on a few depth planes, with holes.
void RandomScene(int seed, cv::Size size, cv::Mat* probability, cv::Mat* depth) {
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  *depth = cv::Mat(size, CV_16UC1, cv::Scalar(1500));
  *probability = cv::Mat(size, CV_32FC1, cv::Scalar(0.05));
  // One draw a statement (y before x), so that the scenes do not depend on the compiler's order of
  // a call's arguments.
  for (int i = 0; i < 25; ++i) {
    const int y = rng.uniform(0, size.height);
    const int x = rng.uniform(0, size.width);
    const int radius = rng.uniform(2, 25);
    cv::circle(*probability, cv::Point(x, y), radius, cv::Scalar(rng.uniform(0.1, 1.0)), cv::FILLED);
    cv::circle(*depth, cv::Point(x, y), radius, cv::Scalar(rng.uniform(0, 4) * 6 + 700), cv::FILLED);
  }
  for (int i = 0; i < 40; ++i) {
    const int x = rng.uniform(0, size.width);
    const int y = rng.uniform(0, size.height);
    depth->at<std::uint16_t>(y, x) = 0;
  }
}

TEST(CleanHandMask, TheCleanerGivesTheMasksOfTheStepsItFusesFrameAfterFrame) {
  HandMaskCleaner cleaner;
  int joined_frames = 0;
  for (int frame = 0; frame < 24; ++frame) {
    cv::Mat probability, depth;
    // Frames of two sizes, so that the cleaner's buffers are both reused and resized.
    RandomScene(frame, frame % 3 == 2 ? cv::Size(90, 70) : cv::Size(160, 120), &probability, &depth);
    HandMaskOptions options;
    options.min_blob_pixels = 20;
    options.flood_max_steps = std::vector<int>{0, 3, 12, -1}[frame % 4];
    options.join_max_steps = std::vector<int>{20, 0, 6, -1, 30}[frame % 5];
    const cv::Mat expected = CleanHandMaskStepByStep(probability, depth, options);
    const cv::Mat& mask = cleaner.Clean(probability, depth, options);
    ASSERT_EQ(mask.size(), depth.size());
    EXPECT_EQ(cv::countNonZero(mask != expected), 0) << "frame " << frame;
    EXPECT_GT(cv::countNonZero(mask), 0) << "frame " << frame;
    HandMaskOptions without_joining = options;
    without_joining.join_max_steps = 0;
    joined_frames += options.join_max_steps != 0 && cv::countNonZero(mask != CleanHandMask(probability, depth, without_joining)) > 0;
  }
  EXPECT_GE(joined_frames, 3) << "the scenes must exercise the joining";
}

}  // namespace
}  // namespace handpose
