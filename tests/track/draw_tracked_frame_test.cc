#include "handpose/track/draw_tracked_frame.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"
#include "handpose/track/draw_depth_agreement.h"

namespace handpose {
namespace {

bool IsGrey(const cv::Vec3b& pixel) { return pixel[0] == pixel[1] && pixel[1] == pixel[2]; }

TEST(DrawTrackedFrame, LaysTheHeatMapsOverTheCropAndTheMeshWhereItProjects) {
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  const cv::Mat depth(camera.height, camera.width, CV_16UC1, cv::Scalar(1000));
  TrackedFrameOverlay overlay;
  overlay.crop.center_u = 200;
  overlay.crop.center_v = 200;
  overlay.crop.center_depth_mm = 1000;
  overlay.crop.side_px = 180;  // 10 image pixels a heat-map pixel
  overlay.heatmap_size = 18;
  std::vector<float> maps(2 * 18 * 18, 0.0f);
  maps[18 * 18 + 4 * 18 + 3] = 1.0f;  // map 2, heat-map pixel (x 3, y 4)
  overlay.heatmaps = maps;
  // A square of two triangles 1 m away around the principal point, 100 mm wide (about 59 px).
  overlay.mesh_positions.resize(3, 4);
  overlay.mesh_positions << -50, 50, 50, -50, -50, -50, 50, 50, 1000, 1000, 1000, 1000;
  overlay.triangles.resize(3, 2);
  overlay.triangles << 0, 0, 1, 2, 2, 3;
  overlay.keypoints.resize(1, 3);
  overlay.keypoints << 500, 400, 1000;

  const cv::Mat picture = DrawTrackedFrame(depth, cv::Mat(), camera, overlay);
  ASSERT_EQ(picture.type(), CV_8UC3);
  ASSERT_EQ(picture.size(), depth.size());
  // Heat-map pixel (3, 4) covers image u in [110 + 30, 110 + 40), v in [110 + 40, 110 + 50): its centre
  // is at (145, 155).
  EXPECT_FALSE(IsGrey(picture.at<cv::Vec3b>(155, 145))) << "the heat map's peak is coloured";
  EXPECT_TRUE(IsGrey(picture.at<cv::Vec3b>(260, 260))) << "the rest of the crop is left grey";
  EXPECT_FALSE(IsGrey(picture.at<cv::Vec3b>(240, 320))) << "the mesh covers the image centre";
  EXPECT_TRUE(IsGrey(picture.at<cv::Vec3b>(240, 420))) << "and not beyond its edge";
  EXPECT_FALSE(IsGrey(picture.at<cv::Vec3b>(400, 500))) << "the keypoint is drawn";

  // Flat maps colour the whole window, and nothing outside it.
  std::vector<float> flat(18 * 18, 0.5f);
  TrackedFrameOverlay flat_overlay;
  flat_overlay.crop = overlay.crop;
  flat_overlay.heatmaps = flat;
  const cv::Mat flat_picture = DrawTrackedFrame(depth, cv::Mat(), camera, flat_overlay);
  EXPECT_FALSE(IsGrey(flat_picture.at<cv::Vec3b>(113, 113))) << "inside the window's corner";
  EXPECT_FALSE(IsGrey(flat_picture.at<cv::Vec3b>(287, 287))) << "inside the opposite corner";
  EXPECT_TRUE(IsGrey(flat_picture.at<cv::Vec3b>(105, 105))) << "outside the window";
  EXPECT_TRUE(IsGrey(flat_picture.at<cv::Vec3b>(295, 200))) << "outside the window";
}

TEST(DrawDepthAgreement, ColoursEachPixelByHowTheModelExplainsIt) {
  // 5 x 1: mask on pixels 0-2 and 4 (pixel 4 without a reading); model on 0, 1 and 3.
  const cv::Mat depth = (cv::Mat_<std::uint16_t>(1, 5) << 500, 500, 600, 700, 0);
  const cv::Mat mask = (cv::Mat_<std::uint8_t>(1, 5) << 255, 255, 255, 0, 255);
  const cv::Mat model = (cv::Mat_<float>(1, 5) << 505.0f, 530.0f, 0.0f, 700.0f, 0.0f);
  const cv::Mat picture = DrawDepthAgreement(depth, mask, model);
  ASSERT_EQ(picture.type(), CV_8UC3);
  ASSERT_EQ(picture.size(), depth.size());
  const auto at = [&](int x) { return picture.at<cv::Vec3b>(0, x); };
  EXPECT_GT(at(0)[1], at(0)[2]) << "explained: green";
  EXPECT_GT(at(0)[1], at(0)[0]);
  EXPECT_GT(at(1)[2], at(1)[1]) << "covered but 30 mm off: orange";
  EXPECT_GT(at(1)[1], at(1)[0]);
  EXPECT_GT(at(2)[2], at(2)[1]) << "not covered: red";
  EXPECT_GT(at(2)[2], at(2)[0]);
  EXPECT_GT(at(3)[0], at(3)[2]) << "model outside the mask: blue";
  EXPECT_TRUE(IsGrey(at(4))) << "a mask pixel without a reading is left as it is";
  DepthAgreementOptions wide;
  wide.tolerance_mm = 40;
  EXPECT_EQ(DrawDepthAgreement(depth, mask, model, wide).at<cv::Vec3b>(0, 1), at(0)) << "within 40 mm: green";
  EXPECT_THROW(DrawDepthAgreement(depth, mask, cv::Mat::zeros(1, 5, CV_16UC1)), Error);
  EXPECT_THROW(DrawDepthAgreement(depth, mask, cv::Mat::zeros(2, 5, CV_32FC1)), Error);
}

}  // namespace
}  // namespace handpose
