#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "handpose/core/file_io.h"
#include "handpose/model/pose_coefficients.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

using testing::RunTool;

const char* kModel = "libhand/hand_palm_parent_medium_wrist_dec_0.05_right.dae";

TEST(HandModelTool, InfoReportsTheCounts) {
  const auto model = testing::SharedDataFile(kModel);
  if (!model) GTEST_SKIP() << testing::MissingSharedData(kModel);
  testing::TempDir dir;
  const auto result = RunTool("hand-model", "info --model " + model->string() + " --report " + (dir / "info.json").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json info = nlohmann::json::parse(ReadFileText(dir / "info.json"));
  EXPECT_EQ(info["vertices"], 1722);
  EXPECT_EQ(info["faces"], 3381);
  EXPECT_EQ(info["joints"].size(), 22u);
  EXPECT_EQ(info["keypoints"].size(), 36u);
  EXPECT_EQ(info["max_influences"], 9);
}

TEST(HandModelTool, PoseWritesAMeshAndKeypoints) {
  const auto model = testing::SharedDataFile(kModel);
  if (!model) GTEST_SKIP() << testing::MissingSharedData(kModel);
  testing::TempDir dir;
  std::string pose = "0 0 600";
  for (int i = 3; i < 42; ++i) pose += i == 17 ? " -0.7" : " 0";
  testing::WriteBytes(dir / "pose.txt", pose + "\n");
  const auto result = RunTool("hand-model", "pose --model " + model->string() + " --coeffs " + (dir / "pose.txt").string() +
                                                " --out " + (dir / "hand.ply").string() + " --keypoints " +
                                                (dir / "keypoints.json").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const std::string ply = ReadFileText(dir / "hand.ply");
  EXPECT_EQ(ply.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  EXPECT_NE(ply.find("element face 3382"), std::string::npos);
  const nlohmann::json keypoints = nlohmann::json::parse(ReadFileText(dir / "keypoints.json"));
  EXPECT_EQ(keypoints.size(), 36u);
  EXPECT_NEAR(keypoints["PALM_6"][2].get<double>(), 600, 80);
}

TEST(HandModelTool, OverlapMeasuresFingersPassingThroughEachOther) {
  testing::TempDir dir;
  // Line 1: the rest pose; line 2: fingers spread, the last finger (keypoint group F4) pushed into its neighbour.
  PoseCoefficients spread = PoseCoefficients::Zero();
  spread[coeff::kPositionZ] = 600;
  for (int f = 0; f < coeff::kFingerCount; ++f) spread[coeff::FingerTheta(f)] = 0.25 * (f - 1.5);
  PoseCoefficients pushed = spread;
  pushed[coeff::FingerTheta(3)] = -0.6;
  std::string lines;
  for (const PoseCoefficients& pose : {PoseCoefficients(PoseCoefficients::Zero()), pushed}) {
    for (int i = 0; i < kPoseCoefficientCount; ++i) lines += std::to_string(pose[i]) + (i + 1 < kPoseCoefficientCount ? " " : "\n");
  }
  testing::WriteBytes(dir / "poses.txt", lines);
  const auto result = RunTool("hand-model", "overlap --coeffs " + (dir / "poses.txt").string() + " --report " +
                                                (dir / "overlap.json").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json report = nlohmann::json::parse(ReadFileText(dir / "overlap.json"));
  ASSERT_EQ(report["poses"], 2);
  EXPECT_EQ(report["per_pose"][0]["overlap_mm"].get<double>(), 0.0);
  EXPECT_EQ(report["per_pose"][0]["worst_pair"], "-");
  const double pushed_overlap = report["per_pose"][1]["overlap_mm"].get<double>();
  EXPECT_GT(pushed_overlap, 5.0);
  EXPECT_LE(report["per_pose"][1]["worst_overlap_mm"].get<double>(), pushed_overlap);
  const std::string pair = report["per_pose"][1]["worst_pair"];
  EXPECT_TRUE(pair.find("F4") != std::string::npos) << "the pushed finger (F4) is one of the worst pair: " << pair;
  EXPECT_NEAR(report["mean_overlap_mm"].get<double>(), pushed_overlap / 2, 1e-9);
  EXPECT_NE(result.stdout_text.find("poses 2, mean overlap"), std::string::npos) << result.stdout_text;
}

// hand-model shape: the user's model is the default hand with the shape file's finger lengths and
// thickness (the keypoints move with the lengths alone); a bad shape file is one line and no model.
TEST(HandModelTool, ShapeWritesTheUsersModel) {
  testing::TempDir dir;
  testing::WriteBytes(dir / "shape.json", R"({"scale": 1.05, "finger_lengths": [1, 1, 1.1, 1, 1], "thickness_offset_mm": 3})");
  const auto result =
      RunTool("hand-model", "shape --shape " + (dir / "shape.json").string() + " --out " + (dir / "user.hand").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_NE(result.stdout_text.find("scale 1.0500 is left to the tools' --scale"), std::string::npos) << result.stdout_text;
  std::string pose = "0 0 600";
  for (int i = 3; i < 42; ++i) pose += " 0";
  testing::WriteBytes(dir / "pose.txt", pose + "\n");
  const auto keypoints = [&](const std::string& model) {
    const auto posed = RunTool("hand-model", "pose " + model + " --coeffs " + (dir / "pose.txt").string() + " --out " +
                                                 (dir / "hand.ply").string() + " --keypoints " + (dir / "k.json").string());
    EXPECT_EQ(posed.exit_code, 0) << posed.stderr_text;
    return nlohmann::json::parse(ReadFileText(dir / "k.json"));
  };
  const nlohmann::json base = keypoints(""), user = keypoints("--model " + (dir / "user.hand").string());
  EXPECT_EQ(user["PALM_6"], base["PALM_6"]) << "the bones stay";
  EXPECT_NE(user["F3_KNU3_A"], base["F3_KNU3_A"]) << "the middle finger is longer";
  EXPECT_EQ(user["F2_KNU3_A"], base["F2_KNU3_A"]) << "the others are not";

  testing::WriteBytes(dir / "bad.json", R"({"scale": 1, "finger_lengths": [1, 1, 1, 1, 1], "thickness_offset_mm": 12})");
  const auto bad = RunTool("hand-model", "shape --shape " + (dir / "bad.json").string() + " --out " + (dir / "bad.hand").string());
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(std::count(bad.stderr_text.begin(), bad.stderr_text.end(), '\n'), 1) << bad.stderr_text;
  EXPECT_NE(bad.stderr_text.find("bad.json"), std::string::npos) << bad.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.hand"));
}

TEST(HandModelTool, BadCoefficientsAreOneLine) {
  const auto model = testing::SharedDataFile(kModel);
  if (!model) GTEST_SKIP() << testing::MissingSharedData(kModel);
  testing::TempDir dir;
  testing::WriteBytes(dir / "pose.txt", "0 0 600 nan\n");
  const auto result = RunTool("hand-model", "pose --model " + model->string() + " --coeffs " + (dir / "pose.txt").string() +
                                                " --out " + (dir / "hand.ply").string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(std::count(result.stderr_text.begin(), result.stderr_text.end(), '\n'), 1) << result.stderr_text;
  EXPECT_NE(result.stderr_text.find("pose.txt: line 1"), std::string::npos) << result.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(dir / "hand.ply"));
}

}  // namespace
}  // namespace handpose
