#include "handpose/synth/sensor_model.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <set>

#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

TEST(SensorModel, QuantisesInDisparitySoStepsGrowWithDistance) {
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  SensorModelOptions options;
  options.noise_at_1m_mm = 0;
  options.edge_dropout = 0;
  Rng rng(1);
  std::vector<int> distinct_near, distinct_far;
  for (const auto& [z0, out] : {std::pair{600.0, &distinct_near}, std::pair{1800.0, &distinct_far}}) {
    cv::Mat ramp(40, 200, CV_32FC1);
    for (int u = 0; u < ramp.cols; ++u) ramp.col(u).setTo(z0 + 0.1 * u);  // 20 mm of slow slope
    const cv::Mat reported = ApplySensorModel(ramp, cv::Mat(), cv::Mat(), camera, options, rng);
    std::set<int> values;
    for (int u = 1; u + 1 < ramp.cols; ++u) values.insert(reported.at<std::uint16_t>(20, u));
    out->push_back(static_cast<int>(values.size()));
  }
  // Quantisation steps: z^2 / (f b) * 1/8 px = 1 mm at 0.6 m, 9 mm at 1.8 m.
  EXPECT_GT(distinct_near[0], 3 * distinct_far[0]);
}

TEST(SensorModel, NoiseGrowsWithDistanceAndShadowsAndEdgesDropOut) {
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  SensorModelOptions options;
  options.edge_dropout = 1.0;
  Rng rng(2);
  cv::Mat depth(100, 100, CV_32FC1, cv::Scalar(900));
  depth(cv::Rect(40, 40, 20, 20)).setTo(600);  // a box in front: edges around it
  cv::Mat shadow(depth.size(), CV_8UC1, cv::Scalar(0));
  shadow(cv::Rect(60, 40, 5, 20)).setTo(255);
  const cv::Mat reported = ApplySensorModel(depth, shadow, cv::Mat(), camera, options, rng);
  EXPECT_EQ(reported.at<std::uint16_t>(50, 62), 0) << "shadowed";
  EXPECT_EQ(reported.at<std::uint16_t>(50, 40), 0) << "on the depth edge";
  EXPECT_NEAR(reported.at<std::uint16_t>(50, 50), 600, 5);
  EXPECT_NEAR(reported.at<std::uint16_t>(10, 10), 900, 8);
  EXPECT_THROW(ApplySensorModel(cv::Mat(4, 4, CV_16UC1), cv::Mat(), cv::Mat(), camera, options, rng), Error);
}

TEST(SensorModel, ThinSurfacesLikeFingertipsDropOutAndWideOnesStay) {
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  SensorModelOptions options;
  options.edge_dropout = 0;
  options.thin_dropout = 1.0;
  options.thin_width_px = 5;
  Rng rng(3);
  cv::Mat depth(80, 120, CV_32FC1, cv::Scalar(1500));
  depth(cv::Rect(20, 10, 3, 60)).setTo(700);   // a 3-pixel "finger"
  depth(cv::Rect(60, 10, 30, 60)).setTo(700);  // a 30-pixel "palm"
  const cv::Mat reported = ApplySensorModel(depth, cv::Mat(), cv::Mat(), camera, options, rng);
  EXPECT_EQ(cv::countNonZero(reported(cv::Rect(20, 12, 3, 56))), 0) << "the thin bar should vanish";
  EXPECT_EQ(cv::countNonZero(reported(cv::Rect(62, 12, 26, 56))), 26 * 56) << "the wide bar should stay";
  options.thin_dropout = 0;
  const cv::Mat kept = ApplySensorModel(depth, cv::Mat(), cv::Mat(), camera, options, rng);
  EXPECT_EQ(cv::countNonZero(kept(cv::Rect(20, 12, 3, 56))), 3 * 56);
}

TEST(SensorModel, ProjectorShadowFallsBesideTheOccluder) {
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  cv::Mat depth(60, 640, CV_32FC1, cv::Scalar(1500));
  depth(cv::Rect(300, 0, 40, 60)).setTo(700);
  // The projector 75 mm to the right sees the occluder shifted left by f b (1/700 - 1/1500) ~ 34 px... in
  // its own image; rebuild its depth by shifting the occluder accordingly.
  cv::Mat projector(depth.size(), CV_32FC1, cv::Scalar(1500));
  const int shift = static_cast<int>(std::lround(camera.fx * 75 / 700.0));
  projector(cv::Rect(300 - shift, 0, 40, 60)).setTo(700);
  const cv::Mat shadow = ProjectorShadow(depth, projector, camera, 75);
  int shadowed = cv::countNonZero(shadow.row(30));
  EXPECT_GT(shadowed, 10);
  EXPECT_EQ(shadow.at<std::uint8_t>(30, 320), 0) << "the occluder itself is lit";
}

}  // namespace
}  // namespace handpose
