#include "handpose/track/find_hand_center.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace handpose {
namespace {

TEST(HandCenterFinder, IsTheCentroidOfTheMaskPixelsNearTheirMedianDepth) {
  cv::Mat depth(120, 160, CV_16UC1, cv::Scalar(2000));
  cv::Mat mask(120, 160, CV_8UC1, cv::Scalar(0));
  // The hand: a 20 x 20 square at 600 mm centred on (50.5, 40.5) (pixels 41-60, 31-50).
  depth(cv::Rect(41, 31, 20, 20)).setTo(600);
  mask(cv::Rect(41, 31, 20, 20)).setTo(255);
  // A stray strip of mask on the wall behind (far from the median depth): must not count.
  mask(cv::Rect(140, 0, 5, 40)).setTo(255);
  HandCenterFinder finder;
  const auto center = finder.Find(mask, depth);
  ASSERT_TRUE(center.has_value());
  EXPECT_NEAR(center->x(), 50.5, 1e-9);
  EXPECT_NEAR(center->y(), 40.5, 1e-9);
  EXPECT_NEAR(center->z(), 600, 1e-9);
  // A second call gives the same answer (the reused histogram is cleared).
  EXPECT_EQ(*finder.Find(mask, depth), *center);
}

TEST(HandCenterFinder, FindsNoHandInATooSmallOrDepthlessMask) {
  cv::Mat depth(60, 80, CV_16UC1, cv::Scalar(0));
  cv::Mat mask(60, 80, CV_8UC1, cv::Scalar(255));
  HandCenterFinder finder;
  EXPECT_FALSE(finder.Find(mask, depth).has_value());  // mask without depth
  depth(cv::Rect(0, 0, 5, 5)).setTo(700);
  EXPECT_FALSE(finder.Find(mask, depth).has_value());  // 25 pixels < 100
}

}  // namespace
}  // namespace handpose
