#include <gtest/gtest.h>

#include <cstdio>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/file_io.h"
#include "handpose/core/png_io.h"
#include "handpose/forest/segmentation_dataset.h"
#include "testing/temp_dir.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

TEST(LabelHandsTool, LabelsASynthCaptureResumesAndRejectsMissingDepth) {
  testing::TempDir dir;
  const std::filesystem::path data = dir / "data", labels = dir / "labels";
  // The poses of the figure in docs/results.md, "Hand labels from colour" (--max-sphere-overlap -1:
  // drawn without synth's check of the fingers for overlap).
  const auto synth = testing::RunTool("synth", "--out " + data.string() + " --frames 2 --seed 5 --color --max-sphere-overlap -1");
  ASSERT_EQ(synth.exit_code, 0) << synth.stderr_text;
  const std::string arguments = "--data " + data.string() + " --out " + labels.string() + " --reference-color 200,30,30 --report " +
                                (dir / "report.json").string();
  const auto result = testing::RunTool("label-hands", arguments);
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  nlohmann::json report = nlohmann::json::parse(ReadFileText(dir / "report.json"));
  EXPECT_EQ(report["frames"], 2);
  EXPECT_EQ(report["labelled"], 2);
  ASSERT_EQ(report["per_frame"].size(), 2u);
  SegmentationErrors errors;
  for (int f = 1; f <= 2; ++f) {
    const cv::Mat mask = ReadPng(labels / DatasetFrameFileName(FrameKind::kMask, 1, f));
    const cv::Mat truth = ReadPng(data / DatasetFrameFileName(FrameKind::kMask, 1, f));
    const cv::Mat depth = ReadDepthPng(data / DatasetFrameFileName(FrameKind::kDepth, 1, f));
    ASSERT_EQ(mask.type(), CV_8UC1);
    EXPECT_EQ(report["per_frame"][static_cast<std::size_t>(f - 1)]["hand_pixels"], cv::countNonZero(mask));
    errors.Add(CompareMasks(mask, truth, depth));
  }
  std::printf("label-hands on 2 synth --color frames: error ratio %.4f over %.0f hand pixels\n", errors.ErrorRatio(), errors.hand_pixels);
  EXPECT_GT(errors.hand_pixels, 2000);
  // Measured 0.175: frame 1's hand is at about 400 mm, where synth's colour registration is 19 px off,
  // more than the flood fill recovers (docs/results.md, "Hand labels from colour"); the colour
  // threshold alone is far worse.
  EXPECT_LT(errors.ErrorRatio(), 0.25) << "labels from the misaligned colour of a VGA capture";

  // A second run keeps the masks (resume); a frame whose depth is missing is an error naming it.
  const auto again = testing::RunTool("label-hands", arguments);
  ASSERT_EQ(again.exit_code, 0) << again.stderr_text;
  report = nlohmann::json::parse(ReadFileText(dir / "report.json"));
  EXPECT_EQ(report["resumed"], 2);
  EXPECT_EQ(report["labelled"], 0);
  std::filesystem::copy_file(data / DatasetFrameFileName(FrameKind::kRgb, 1, 1), data / DatasetFrameFileName(FrameKind::kRgb, 1, 3));
  const auto missing = testing::RunTool("label-hands", arguments);
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.stderr_text.find("label-hands: error: "), std::string::npos) << missing.stderr_text;
  EXPECT_NE(missing.stderr_text.find("depth_1_0000003.png: missing"), std::string::npos) << missing.stderr_text;
  const auto empty = testing::RunTool("label-hands", "--data " + labels.string() + " --camera 2");
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_NE(empty.stderr_text.find("holds no colour frames of camera 2"), std::string::npos) << empty.stderr_text;
}

}  // namespace
}  // namespace handpose
