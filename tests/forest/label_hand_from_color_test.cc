#include "handpose/forest/label_hand_from_color.h"

#include <gtest/gtest.h>

#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/png_io.h"
#include "handpose/forest/hand_color_distance.h"
#include "handpose/forest/segmentation_dataset.h"
#include "handpose/synth/synthesize_dataset.h"
#include "testing/libhand_model.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

// Half the NYU camera's resolution: pixel sizes of the options halve too.
constexpr int kScale = 2;
constexpr int kFrames = 6;

SynthOptions HalfResolutionColorDataset(const std::filesystem::path& out, const ColorFrameOptions& color) {
  SynthOptions options;
  options.out = out;
  options.frames = kFrames;
  options.users = 2;
  options.seed = 21;
  options.camera.width /= kScale;
  options.camera.height /= kScale;
  options.camera.fx /= kScale;
  options.camera.fy /= kScale;
  options.camera.cx /= kScale;
  options.camera.cy /= kScale;
  options.poses.min_depth_mm = 450;
  options.poses.max_depth_mm = 750;
  options.sensor.thin_width_px /= kScale;
  options.color = true;
  options.color_frame = color;
  options.color_frame.registration_offset_px /= kScale;
  return options;
}

HandLabelOptions HalfResolutionLabelOptions() {
  HandLabelOptions options;
  options.median_size = 3;
  options.grabcut_margin_px /= kScale;
  options.flood_radius_px /= kScale;
  options.flood_depth_step_mm *= kScale;  // neighbours are twice as far apart on a slanted surface
  options.min_blob_pixels /= kScale * kScale;
  return options;
}

struct Errors {
  SegmentationErrors full, color_only;
};

// The full pipeline and the colour threshold alone against the ground truth, over every frame.
Errors LabelDataset(const SynthOptions& options) {
  SynthesizeDataset(testing::DefaultHandModel(), options);
  Errors errors;
  for (int f = 1; f <= options.frames; ++f) {
    const cv::Mat depth = ReadDepthPng(options.out / DatasetFrameFileName(FrameKind::kDepth, 1, f));
    const cv::Mat truth = ReadPng(options.out / DatasetFrameFileName(FrameKind::kMask, 1, f));
    const cv::Mat rgb = ReadPng(options.out / DatasetFrameFileName(FrameKind::kRgb, 1, f));
    const HandLabelOptions label_options = HalfResolutionLabelOptions();
    const SegmentationErrors full = CompareMasks(LabelHandFromColor(rgb, depth, label_options), truth, depth);
    const cv::Mat threshold = HandColorDistance(rgb, label_options.color) <= 1.0f;
    const SegmentationErrors color_only = CompareMasks(threshold, truth, depth);
    std::printf("frame %d: %.0f hand pixels, full %.3f (FP %.0f, FN %.0f), colour threshold %.3f\n", f, full.hand_pixels,
                full.ErrorRatio(), full.false_positives, full.false_negatives, color_only.ErrorRatio());
    errors.full.Add(full);
    errors.color_only.Add(color_only);
  }
  std::printf("error ratio: full %.4f (FP share %.2f), colour threshold alone %.4f\n", errors.full.ErrorRatio(),
              errors.full.FalsePositiveShare(), errors.color_only.ErrorRatio());
  return errors;
}

TEST(LabelHandFromColor, MisalignedColourIsFixedByGraphCutAndDepthFloodFill) {
  testing::TempDir dir;
  const Errors errors = LabelDataset(HalfResolutionColorDataset(dir / "misaligned", ColorFrameOptions()));
  ASSERT_GT(errors.full.hand_pixels, 1000 * kFrames / (kScale * kScale));
  // Measured: 0.042 full pipeline, 0.346 colour threshold alone (seed 21, 6 frames at 320x240).
  EXPECT_LT(errors.full.ErrorRatio(), 0.07);
  EXPECT_GT(errors.color_only.ErrorRatio(), 4 * errors.full.ErrorRatio()) << "the colour threshold alone is much worse";
}

TEST(LabelHandFromColor, AlignedColourIsNearlyExact) {
  testing::TempDir dir;
  const Errors errors = LabelDataset(HalfResolutionColorDataset(dir / "aligned", ColorFrameOptions::Aligned()));
  // Measured: 0.023 full pipeline, 0.192 colour threshold alone.
  EXPECT_LT(errors.full.ErrorRatio(), 0.05);
  EXPECT_GT(errors.color_only.ErrorRatio(), 3 * errors.full.ErrorRatio()) << "the distractor and the noise stay in the threshold";
}

TEST(LabelHandFromColor, IsDeterministicAndEmptyWithoutPaint) {
  cv::Mat depth(60, 80, CV_16UC1, cv::Scalar(1500));
  cv::Mat rgb(60, 80, CV_8UC3, cv::Scalar(40, 120, 200));
  cv::rectangle(depth, cv::Rect(20, 15, 24, 30), cv::Scalar(700), cv::FILLED);
  EXPECT_EQ(cv::countNonZero(LabelHandFromColor(rgb, depth)), 0) << "no red, no hand";
  // The paint shifted 3 pixels right of the hand seen in depth, and a red patch far away.
  cv::rectangle(rgb, cv::Rect(23, 15, 24, 30), cv::Scalar(200, 30, 30), cv::FILLED);
  cv::rectangle(rgb, cv::Rect(60, 5, 12, 12), cv::Scalar(190, 35, 25), cv::FILLED);
  HandLabelOptions options;
  options.grabcut_margin_px = 6;
  options.flood_radius_px = 5;
  const cv::Mat mask = LabelHandFromColor(rgb, depth, options);
  EXPECT_EQ(cv::countNonZero(mask), 24 * 30) << "exactly the hand seen in depth";
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(20, 15, 24, 30))), 24 * 30);
  EXPECT_EQ(cv::countNonZero(mask != LabelHandFromColor(rgb, depth, options)), 0) << "deterministic";
}

TEST(LabelHandFromColor, BadInputsAreClearErrors) {
  const cv::Mat depth(60, 80, CV_16UC1, cv::Scalar(1000));
  const cv::Mat rgb(60, 80, CV_8UC3, cv::Scalar(200, 30, 30));
  const auto message = [](const auto& call) {
    try {
      call();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] { LabelHandFromColor(rgb(cv::Rect(0, 0, 40, 30)), depth); }).find("differ in size"), std::string::npos);
  EXPECT_NE(message([&] { LabelHandFromColor(cv::Mat(60, 80, CV_8UC1, cv::Scalar(0)), depth); }).find("CV_8UC3"), std::string::npos);
  EXPECT_NE(message([&] { LabelHandFromColor(rgb, cv::Mat(60, 80, CV_32FC1, cv::Scalar(0))); }).find("CV_16UC1"), std::string::npos);
  EXPECT_NE(message([&] { LabelHandFromColor(cv::Mat(), depth); }).find("empty"), std::string::npos);
  EXPECT_NE(message([&] { LabelHandFromColor(rgb, cv::Mat()); }).find("empty"), std::string::npos);
  HandLabelOptions options;
  options.median_size = 4;
  EXPECT_NE(message([&] { LabelHandFromColor(rgb, depth, options); }).find("median_size"), std::string::npos);
  options = HandLabelOptions();
  options.color.reference_rgb = cv::Vec3b(128, 128, 128);
  EXPECT_NE(message([&] { LabelHandFromColor(rgb, depth, options); }).find("saturated"), std::string::npos);
  EXPECT_EQ(cv::countNonZero(LabelHandFromColor(rgb, depth)), 60 * 80) << "all red and flat: all hand";
  cv::Mat speck(60, 80, CV_8UC3, cv::Scalar(40, 120, 200));
  speck(cv::Rect(10, 10, 2, 2)).setTo(cv::Scalar(200, 30, 30));  // fewer pixels than grabCut's k-means needs
  HandLabelOptions no_median;
  no_median.median_size = 1;
  no_median.min_blob_pixels = 1;
  no_median.flood_radius_px = 0;
  EXPECT_EQ(cv::countNonZero(LabelHandFromColor(speck, depth, no_median)), 4) << "too few pixels for the graph cut: colour stands";
}

}  // namespace
}  // namespace handpose
