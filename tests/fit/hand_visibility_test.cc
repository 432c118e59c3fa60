#include "handpose/fit/hand_visibility.h"

#include <gtest/gtest.h>

#include "handpose/core/error.h"

namespace handpose {
namespace {

// A 20 x 10 scene: the model covers columns 0-9 at 700 mm; an arm (not hand) at 600 mm lies over
// columns 0-3, the observed hand at 702 mm over columns 4-7, and columns 8-9 have no reading.
struct Scene {
  cv::Mat observed = cv::Mat(10, 20, CV_16UC1, cv::Scalar(0));
  cv::Mat mask = cv::Mat(10, 20, CV_8UC1, cv::Scalar(0));
  cv::Mat rendered = cv::Mat(10, 20, CV_16UC1, cv::Scalar(0));
  Scene() {
    rendered.colRange(0, 10).setTo(700);
    observed.colRange(0, 4).setTo(600);
    observed.colRange(4, 8).setTo(702);
    mask.colRange(4, 8).setTo(255);
    observed.colRange(10, 20).setTo(1500);  // background beside the model: not counted
  }
};

TEST(HandVisibility, CountsModelPixelsBehindWhatIsNotTheHand) {
  const Scene scene;
  const HandVisibility visibility = MeasureHandVisibility(scene.observed, scene.mask, scene.rendered);
  EXPECT_EQ(visibility.model_pixels, 80) << "columns 8-9 have no reading";
  EXPECT_EQ(visibility.hidden_pixels, 40);
  EXPECT_DOUBLE_EQ(visibility.HiddenFraction(), 0.5);
}

TEST(HandVisibility, AnOccluderCloserThanTheToleranceOrInTheMaskHidesNothing) {
  Scene scene;
  EXPECT_EQ(MeasureHandVisibility(scene.observed, scene.mask, scene.rendered, 100).hidden_pixels, 0)
      << "the arm lies only 100 mm in front";
  scene.mask.colRange(0, 4).setTo(255);  // the reading in front is hand (a finger over the palm)
  EXPECT_EQ(MeasureHandVisibility(scene.observed, scene.mask, scene.rendered).hidden_pixels, 0);
}

TEST(HandVisibility, AddsOverCamerasAndIsZeroWithoutModelPixels) {
  const Scene scene;
  HandVisibility total = MeasureHandVisibility(scene.observed, scene.mask, scene.rendered);
  total += MeasureHandVisibility(scene.observed, scene.mask, cv::Mat(10, 20, CV_16UC1, cv::Scalar(0)));
  EXPECT_EQ(total.model_pixels, 80);
  EXPECT_DOUBLE_EQ(total.HiddenFraction(), 0.5);
  EXPECT_DOUBLE_EQ(HandVisibility{}.HiddenFraction(), 0.0);
}

TEST(HandVisibility, RejectsMismatchedImages) {
  const Scene scene;
  EXPECT_THROW(MeasureHandVisibility(scene.observed, scene.mask, cv::Mat(10, 21, CV_16UC1, cv::Scalar(0))), Error);
  EXPECT_THROW(MeasureHandVisibility(scene.observed, scene.mask, cv::Mat(10, 20, CV_32FC1, cv::Scalar(0))), Error);
  EXPECT_THROW(MeasureHandVisibility(scene.observed, scene.mask, scene.rendered, -1), Error);
}

}  // namespace
}  // namespace handpose
