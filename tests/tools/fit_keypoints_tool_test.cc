#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "handpose/core/file_io.h"
#include "handpose/ik/pose_record.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

using testing::RunTool;

const char* kModel = "libhand/hand_palm_parent_medium_wrist_dec_0.05_right.dae";
const char* kLabels = "nyu/nyu_test_groundtruth_label_0001-2000.txt";
const char* kPredictions = "nyu/test_predictions.mat";

TEST(FitKeypointsTool, FitsNyuLabelsAndEvaluateReadsThePoses) {
  const auto model = testing::SharedDataFile(kModel);
  const auto labels = testing::SharedDataFile(kLabels);
  if (!model) GTEST_SKIP() << testing::MissingSharedData(kModel);
  if (!labels) GTEST_SKIP() << testing::MissingSharedData(kLabels);
  testing::TempDir dir;
  const std::string poses = (dir / "poses.jsonl").string();
  const auto result = RunTool("fit-keypoints", "--labels " + labels->string() + " --model " + model->string() +
                                                   " --frames 5 --dof 42 --out " + poses + " --report " +
                                                   (dir / "report.json").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const std::vector<PoseRecord> records = ReadPoseRecords(poses);
  ASSERT_EQ(records.size(), 5u);
  EXPECT_EQ(records[4].frame, 5);
  for (const PoseRecord& record : records) EXPECT_LT(record.residual_mm, 3.0) << "frame " << record.frame;
  const nlohmann::json report = nlohmann::json::parse(ReadFileText(dir / "report.json"));
  EXPECT_EQ(report["frames"], 5);
  EXPECT_LT(report["mean_residual_mm"].get<double>(), 2.5);
  ASSERT_EQ(report["people"].size(), 1u) << "five frames of one person";
  EXPECT_EQ(report["people"][0]["first_frame"], 1);
  EXPECT_EQ(report["people"][0]["last_frame"], 5);
  EXPECT_EQ(report["people"][0]["scale"], report["scale"]);

  // evaluate joints takes poses.jsonl as --pred; the truth is cut to the 5 frames fitted.
  const std::string text = ReadFileText(*labels);
  std::size_t end = 0;
  for (int line = 0; line < 5; ++line) end = text.find('\n', end) + 1;
  testing::WriteBytes(dir / "truth.txt", text.substr(0, end));
  const auto evaluation = RunTool("evaluate", "joints --truth " + (dir / "truth.txt").string() + " --pred " + poses +
                                                  " --report " + (dir / "evaluation.json").string());
  ASSERT_EQ(evaluation.exit_code, 0) << evaluation.stderr_text;
  EXPECT_NE(evaluation.stdout_text.find("poses"), std::string::npos) << evaluation.stdout_text;
}

TEST(FitKeypointsTool, PredictionsWithPalmDepth) {
  const auto model = testing::SharedDataFile(kModel);
  const auto labels = testing::SharedDataFile(kLabels);
  const auto predictions = testing::SharedDataFile(kPredictions);
  if (!model || !labels || !predictions) GTEST_SKIP() << testing::MissingSharedData(kPredictions);
  testing::TempDir dir;
  const auto result = RunTool("fit-keypoints", "--labels " + predictions->string() + " --model " + model->string() +
                                                   " --palm-depth-from " + labels->string() + " --frames 3 --out " +
                                                   (dir / "poses.jsonl").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const std::vector<PoseRecord> records = ReadPoseRecords(dir / "poses.jsonl");
  ASSERT_EQ(records.size(), 3u);
  for (const PoseRecord& record : records) {
    EXPECT_LT(record.residual_px, 8.0) << "frame " << record.frame;
    EXPECT_GT(record.keypoints[0].confidence, 0);
  }
}

TEST(FitKeypointsTool, ReadsTheKeypointsOfASynthDataset) {
  testing::TempDir dir;
  const auto synth = RunTool("synth", "--out " + (dir / "seq").string() + " --frames 3 --sequence --seed 4");
  ASSERT_EQ(synth.exit_code, 0) << synth.stderr_text;
  const auto result = RunTool("fit-keypoints", "--labels " + (dir / "seq" / "joint_data.mat").string() +
                                                   " --dof 42 --out " + (dir / "poses.jsonl").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const std::vector<PoseRecord> records = ReadPoseRecords(dir / "poses.jsonl");
  ASSERT_EQ(records.size(), 3u);
  // The default hand fitted to its own keypoints at 42 DOF: 4.2-4.4 mm here, where the user's finger
  // lengths (synth varies them by up to 8 %) differ from the model's, 0.6 mm on seed 13's user.
  for (const PoseRecord& record : records) EXPECT_LT(record.residual_mm, 8.0) << "frame " << record.frame;
}

TEST(FitKeypointsTool, BadLabelsAreOneLine) {
  testing::TempDir dir;
  testing::WriteBytes(dir / "labels.txt", "1 2 3\n");
  const auto result = RunTool("fit-keypoints", "--labels " + (dir / "labels.txt").string() + " --out " +
                                                   (dir / "poses.jsonl").string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(std::count(result.stderr_text.begin(), result.stderr_text.end(), '\n'), 1) << result.stderr_text;
  EXPECT_NE(result.stderr_text.find("labels.txt: line 1"), std::string::npos) << result.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(dir / "poses.jsonl"));
}

TEST(EvaluateTool, BadPosesFileIsOneLine) {
  const auto labels = testing::SharedDataFile(kLabels);
  if (!labels) GTEST_SKIP() << testing::MissingSharedData(kLabels);
  testing::TempDir dir;
  testing::WriteBytes(dir / "poses.jsonl", "{\"frame\": 1, \"coeff\n");
  const auto result = RunTool("evaluate", "joints --truth " + labels->string() + " --pred " +
                                              (dir / "poses.jsonl").string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(std::count(result.stderr_text.begin(), result.stderr_text.end(), '\n'), 1) << result.stderr_text;
  EXPECT_NE(result.stderr_text.find("poses.jsonl: line 1: "), std::string::npos) << result.stderr_text;
}

}  // namespace
}  // namespace handpose
