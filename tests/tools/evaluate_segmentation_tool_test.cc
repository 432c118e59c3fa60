#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "handpose/core/depth_png.h"
#include "handpose/core/file_io.h"
#include "handpose/core/png_io.h"
#include "handpose/forest/train_forest.h"
#include "testing/temp_dir.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

// A dataset of discs ("hands") in front of a wall, written in synth's layout.
std::vector<ForestTrainingImage> WriteToyDataset(const std::filesystem::path& dir, int frames, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<ForestTrainingImage> images;
  for (int f = 1; f <= frames; ++f) {
    ForestTrainingImage image{cv::Mat(60, 80, CV_16UC1, cv::Scalar(1400)), cv::Mat(60, 80, CV_8UC1, cv::Scalar(0))};
    const int x = static_cast<int>(rng.Uniform(15, 65)), y = static_cast<int>(rng.Uniform(15, 45));
    const cv::Point centre(x, y);
    cv::circle(image.depth, centre, 8, cv::Scalar(650), cv::FILLED);
    cv::circle(image.mask, centre, 8, cv::Scalar(255), cv::FILLED);
    char name[64];
    std::snprintf(name, sizeof(name), "depth_1_%07d.png", f);
    WriteDepthPng(dir / name, image.depth, DepthPngEncoding::kNyuPacked);
    std::snprintf(name, sizeof(name), "mask_1_%07d.png", f);
    WritePng(dir / name, image.mask);
    images.push_back(image);
  }
  return images;
}

TEST(EvaluateSegmentationTool, ReportsThePapersMeasure) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir / "train");
  std::filesystem::create_directories(dir / "test");
  ForestTrainingOptions options;
  options.trees = 1;
  options.max_height = 10;
  options.candidates = 200;
  options.pixels_per_class = 50;
  options.features.max_offset = 20000;
  WriteForestFile(dir / "forest.bin", TrainDecisionForest(WriteToyDataset(dir / "train", 20, 1), options), options.ToJson());
  WriteToyDataset(dir / "test", 4, 2);
  const auto result = testing::RunTool("evaluate", "segmentation --raw --forest " + (dir / "forest.bin").string() + " --data " +
                                                       (dir / "test").string() + " --report " + (dir / "report.json").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json report = nlohmann::json::parse(ReadFileText(dir / "report.json"));
  EXPECT_EQ(report["frames"], 4);
  EXPECT_LT(report["error_ratio"].get<double>(), 0.15) << "a one-tree forest on a toy scene";
  EXPECT_EQ(report["per_frame"].size(), 4u);
  for (const char* key : {"false_positive_share", "false_negative_share"}) EXPECT_TRUE(report.contains(key)) << key;

  // Strided with the outline refined at full resolution: no worse than every pixel evaluated (block
  // interiors take their sample's answer, which also smooths away isolated errors).
  const auto refined = testing::RunTool("evaluate", "segmentation --raw --stride 4 --refine-boundaries --forest " +
                                                        (dir / "forest.bin").string() + " --data " + (dir / "test").string() +
                                                        " --report " + (dir / "refined.json").string());
  ASSERT_EQ(refined.exit_code, 0) << refined.stderr_text;
  EXPECT_LE(nlohmann::json::parse(ReadFileText(dir / "refined.json"))["error_ratio"].get<double>(),
            report["error_ratio"].get<double>() + 0.02);
  const auto bad_stride = testing::RunTool("evaluate", "segmentation --stride 2 --refine-stride 4 --forest " +
                                                           (dir / "forest.bin").string() + " --data " + (dir / "test").string());
  EXPECT_EQ(bad_stride.exit_code, 1);
  EXPECT_NE(bad_stride.stderr_text.find("refine_stride must lie in [1, stride]"), std::string::npos) << bad_stride.stderr_text;

  const auto missing = testing::RunTool("evaluate", "segmentation --forest " + (dir / "test" / "mask_1_0000001.png").string() +
                                                        " --data " + (dir / "test").string());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.stderr_text.find("not a handpose file"), std::string::npos) << missing.stderr_text;
}

TEST(TrainForestTool, ASetPagedFromACacheFileGivesTheSameForestFile) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir / "train");
  std::filesystem::create_directories(dir / "cache");
  WriteToyDataset(dir / "train", 12, 3);
  const std::string common = "--data " + (dir / "train").string() + " --trees 2 --height 8 --candidates 490 --pixels-per-image 100 ";
  const auto loaded = testing::RunTool("train-forest", common + "--out " + (dir / "loaded.bin").string());
  ASSERT_EQ(loaded.exit_code, 0) << loaded.stderr_text;
  EXPECT_NE(loaded.stdout_text.find("held in memory"), std::string::npos) << loaded.stdout_text;
  // A budget of 0.05 MB (the set is 0.17 MB): paged, a few images a pass.
  const auto paged = testing::RunTool("train-forest", common + "--out " + (dir / "paged.bin").string() +
                                                          " --memory-budget-mb 0.05 --cache-dir " + (dir / "cache").string());
  ASSERT_EQ(paged.exit_code, 0) << paged.stderr_text;
  EXPECT_NE(paged.stdout_text.find("paged from a cache file"), std::string::npos) << paged.stdout_text;
  EXPECT_EQ(ReadFileText(dir / "loaded.bin"), ReadFileText(dir / "paged.bin"));
  EXPECT_TRUE(std::filesystem::is_empty(dir / "cache"));
  const auto no_cache = testing::RunTool("train-forest", common + "--out " + (dir / "x.bin").string() +
                                                             " --memory-budget-mb 0.05 --cache-dir " + (dir / "none").string());
  EXPECT_EQ(no_cache.exit_code, 1);
  EXPECT_NE(no_cache.stderr_text.find("none"), std::string::npos) << no_cache.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.bin"));
}

}  // namespace
}  // namespace handpose
