// The label-free figures of a fit (depth_agreement.h): exact counts on small hand-made images, and on a
// rendered hand the true pose scoring near 100 % while a pose moved by 20 mm scores far lower.
#include "handpose/track/depth_agreement.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "handpose/core/error.h"
#include "handpose/track/depth_agreement_scorer.h"
#include "handpose/track/tracking_summary.h"
#include "testing/libhand_model.h"
#include "testing/small_camera.h"

namespace handpose {
namespace {

TEST(DepthAgreement, CountsTheMaskPixelsTheModelExplains) {
  // 4 x 1: mask on pixels 0-2 (pixel 2 without a reading); model on 0, 1 and 3.
  cv::Mat depth = (cv::Mat_<std::uint16_t>(1, 4) << 500, 500, 0, 700);
  cv::Mat mask = (cv::Mat_<std::uint8_t>(1, 4) << 255, 255, 255, 0);
  cv::Mat model = (cv::Mat_<float>(1, 4) << 505.0f, 530.0f, 0.0f, 700.0f);
  const DepthAgreement agreement = MeasureDepthAgreement(depth, mask, model);
  EXPECT_EQ(agreement.mask_pixels, 2);
  EXPECT_DOUBLE_EQ(agreement.within_tolerance, 0.5);           // 5 mm in, 30 mm out
  EXPECT_DOUBLE_EQ(agreement.mean_abs_difference_mm, 17.5);    // (5 + 30) / 2
  EXPECT_DOUBLE_EQ(agreement.silhouette_iou, 2.0 / 4.0);       // {0, 1} of {0, 1, 2, 3}
  DepthAgreementOptions wide;
  wide.tolerance_mm = 40;
  EXPECT_DOUBLE_EQ(MeasureDepthAgreement(depth, mask, model, wide).within_tolerance, 1.0);
  EXPECT_EQ(agreement.ToJson().at("within_10mm"), 0.5);
  EXPECT_EQ(agreement.ToJson(wide).count("within_40mm"), 1u);
  // A mask pixel the model does not cover counts as unexplained.
  model.at<float>(0, 0) = 0;
  EXPECT_DOUBLE_EQ(MeasureDepthAgreement(depth, mask, model).within_tolerance, 0.0);
  // Nothing masked: zeros, not NaN.
  const DepthAgreement empty = MeasureDepthAgreement(depth, cv::Mat::zeros(1, 4, CV_8UC1), cv::Mat::zeros(1, 4, CV_32FC1));
  EXPECT_EQ(empty.mask_pixels, 0);
  EXPECT_EQ(empty.within_tolerance, 0);
  EXPECT_EQ(empty.silhouette_iou, 0);
}

TEST(DepthAgreement, BadInputsAreErrors) {
  const cv::Mat depth = cv::Mat::zeros(2, 2, CV_16UC1), mask = cv::Mat::zeros(2, 2, CV_8UC1);
  EXPECT_THROW(MeasureDepthAgreement(depth, mask, cv::Mat::zeros(2, 2, CV_16UC1)), Error);
  EXPECT_THROW(MeasureDepthAgreement(depth, mask, cv::Mat::zeros(3, 2, CV_32FC1)), Error);
  DepthAgreementOptions options;
  options.tolerance_mm = 0;
  EXPECT_THROW(MeasureDepthAgreement(depth, mask, cv::Mat::zeros(2, 2, CV_32FC1), options), Error);
}

PoseRecord RecordAt(double x_mm) {
  PoseRecord record;
  record.coefficients = PoseCoefficients::Zero();
  record.coefficients[coeff::kPositionX] = x_mm;
  record.coefficients[coeff::kPositionY] = -10;
  record.coefficients[coeff::kPositionZ] = 600;
  record.coefficients[coeff::kOrientationX] = 0.2;
  record.coefficients[coeff::FingerKnuckleMid(1)] = -0.6;
  record.scale = 1.0;
  return record;
}

TEST(DepthAgreementScorer, TheTruePoseScoresNearAllAndAMovedOneFarLower) {
  const CameraIntrinsics camera = testing::SmallNyuCamera(2);
  DepthAgreementScorer scorer(testing::DefaultHandModel(), camera);
  EXPECT_FALSE(scorer.renderer().empty());
  // The frame: the model's own depth at the true pose, its silhouette the mask.
  const PoseRecord truth = RecordAt(0);
  scorer.Score(cv::Mat::zeros(camera.height, camera.width, CV_16UC1), cv::Mat::zeros(camera.height, camera.width, CV_8UC1),
               truth);
  cv::Mat depth;
  scorer.rendered().convertTo(depth, CV_16UC1);
  const cv::Mat mask = scorer.rendered() > 0;
  ASSERT_GT(cv::countNonZero(mask), 500);

  const DepthAgreement right = scorer.Score(depth, mask, truth);
  EXPECT_GT(right.within_tolerance, 0.99);
  EXPECT_LT(right.mean_abs_difference_mm, 1.0);
  EXPECT_GT(right.silhouette_iou, 0.99);
  const DepthAgreement moved = scorer.Score(depth, mask, RecordAt(20));
  EXPECT_LT(moved.within_tolerance, 0.6);
  EXPECT_LT(moved.silhouette_iou, 0.6);
  EXPECT_GT(moved.mean_abs_difference_mm, 3 * right.mean_abs_difference_mm + 2);

  // The report carries every frame's figures and their mean.
  TrackingSummary summary;
  summary.AddTracked(truth);
  summary.AddDepthAgreement(1, right, scorer.options(), scorer.renderer());
  summary.AddDepthAgreement(2, moved, scorer.options(), scorer.renderer());
  const nlohmann::json report = summary.ToJson(1.0).at("depth_agreement");
  EXPECT_EQ(report.at("frames"), 2);
  EXPECT_EQ(report.at("per_frame").size(), 2u);
  EXPECT_EQ(report.at("per_frame")[1].at("frame"), 2);
  EXPECT_NEAR(report.at("mean").at("within_10mm").get<double>(), (right.within_tolerance + moved.within_tolerance) / 2,
              1e-12);
  EXPECT_EQ(report.at("renderer"), scorer.renderer());
  EXPECT_NE(summary.Describe().find("silhouette IoU"), std::string::npos);
}

}  // namespace
}  // namespace handpose
