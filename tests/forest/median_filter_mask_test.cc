#include "handpose/forest/median_filter_mask.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"
#include "handpose/core/random.h"

namespace handpose {
namespace {

// Blobs, thin lines and speckle, touching the borders: where a median filter has work to do.
cv::Mat MessyMask(std::uint64_t seed) {
  Rng rng(seed);
  cv::Mat mask(61, 83, CV_8UC1, cv::Scalar(0));
  for (int i = 0; i < 6; ++i) {
    const int x = static_cast<int>(rng.Uniform(-5, 88)), y = static_cast<int>(rng.Uniform(-5, 66));
    const int radius = static_cast<int>(rng.Uniform(2, 14));
    cv::circle(mask, cv::Point(x, y), radius, cv::Scalar(255), cv::FILLED);
  }
  cv::line(mask, cv::Point(0, 30), cv::Point(82, 35), cv::Scalar(255), 1);
  for (int i = 0; i < 400; ++i) {
    const int row = static_cast<int>(rng.Uniform(0, 61)), col = static_cast<int>(rng.Uniform(0, 83));
    mask.at<std::uint8_t>(row, col) ^= 255;
  }
  return mask;
}

TEST(MedianFilterMask, EqualsOpenCvsMedianOnBinaryMasks) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const cv::Mat mask = MessyMask(seed);
    for (int size : {3, 5, 7, 9}) {
      cv::Mat expected;
      cv::medianBlur(mask, expected, size);
      const cv::Mat filtered = MedianFilterMask(mask, size);
      ASSERT_EQ(filtered.type(), CV_8UC1);
      EXPECT_EQ(cv::countNonZero(filtered != expected), 0) << "seed " << seed << ", size " << size;
    }
    EXPECT_EQ(cv::countNonZero(MedianFilterMask(mask, 1) != mask), 0) << "size 1 keeps the mask";
  }
  // Any non-zero value counts as set; the answer is 0/255.
  cv::Mat ones(9, 9, CV_8UC1, cv::Scalar(1));
  EXPECT_EQ(cv::countNonZero(MedianFilterMask(ones, 5) == 255), 81);
}

TEST(MedianFilterMask, RejectsBadInput) {
  EXPECT_THROW(MedianFilterMask(cv::Mat(4, 4, CV_32FC1, cv::Scalar(0)), 3), Error);
  EXPECT_THROW(MedianFilterMask(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)), 4), Error);
  EXPECT_THROW(MedianFilterMask(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)), 257), Error);
}

}  // namespace
}  // namespace handpose
