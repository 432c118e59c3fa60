#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"
#include "handpose/core/png_io.h"
#include "handpose/eval/evaluation_report.h"
#include "handpose/eval/success_plot.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

NamedJointErrors Method(const std::string& name, bool depth, double offset) {
  JointFrames truth(10, JointFrame::Constant(14, 3, 800));
  JointFrames predicted = truth;
  for (std::size_t f = 0; f < predicted.size(); ++f) predicted[f](0, 0) += offset * static_cast<double>(f);
  return {name, EvaluateJoints(truth, predicted, depth, NyuCameraIntrinsics())};
}

TEST(EvaluationReport, HasTheDocumentedKeys) {
  const nlohmann::json report = EvaluationReport("truth.txt", {Method("a", true, 1), Method("b", false, 2)});
  EXPECT_EQ(report["truth"], "truth.txt");
  EXPECT_EQ(report["joints"].size(), 14u);
  ASSERT_EQ(report["predictions"].size(), 2u);
  const auto& a = report["predictions"][0];
  for (const char* key : {"name", "frames", "mean_error_mm", "mean_error_px", "per_joint_mm", "success_rate"}) {
    EXPECT_TRUE(a.contains(key)) << key;
  }
  EXPECT_EQ(a["frames"], 10);
  EXPECT_EQ(a["success_rate"].size(), 81u);
  EXPECT_EQ(a["success_rate"][80][1], 1.0);
  EXPECT_EQ(a["success_rate_unit"], "mm");
  const auto& b = report["predictions"][1];
  EXPECT_FALSE(b.contains("mean_error_mm")) << "UV-only input has no 3D error";
  EXPECT_EQ(b["success_rate_unit"], "px");
}

TEST(SuccessPlot, DrawsOnePanelPerUnitWithTheCurves) {
  const cv::Mat one = DrawSuccessPlot({Method("a", true, 1)});
  const cv::Mat two = DrawSuccessPlot({Method("a", true, 1), Method("b", false, 2)});
  EXPECT_EQ(two.cols, 2 * one.cols);
  EXPECT_EQ(one.type(), CV_8UC3);
  // The first line colour appears on the plot.
  cv::Mat mask;
  cv::inRange(one, cv::Scalar(170, 105, 0), cv::Scalar(186, 123, 8), mask);
  EXPECT_GT(cv::countNonZero(mask), 100);
  EXPECT_THROW(DrawSuccessPlot({}), Error);
}

TEST(SuccessPlot, WritesAPng) {
  testing::TempDir dir;
  WriteSuccessPlot(dir / "plot.png", {Method("a", true, 1)});
  EXPECT_EQ(ReadPng(dir / "plot.png").type(), CV_8UC3);
}

}  // namespace
}  // namespace handpose
