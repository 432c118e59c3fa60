#include "handpose/forest/segmentation_dataset.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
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
