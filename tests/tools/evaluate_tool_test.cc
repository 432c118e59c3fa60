#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "handpose/core/file_io.h"
#include "handpose/core/png_io.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

using testing::RunTool;

int CountLines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

TEST(EvaluateTool, HelpDescribesTheSubcommand) {
  const auto result = RunTool("evaluate", "joints --help");
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_NE(result.stdout_text.find("--truth"), std::string::npos);
  EXPECT_NE(result.stdout_text.find("--plot"), std::string::npos);
}

TEST(EvaluateTool, NyuFramesReportPlotAndTable) {
  const std::string truth = "nyu/nyu_test_groundtruth_label_0001-2000.txt";
  const std::string deep_prior = "nyu/DeepPrior++_predictions_0001-2000.txt";
  const std::string paper = "nyu/test_predictions.mat";
  for (const std::string& name : {truth, deep_prior, paper}) {
    if (!testing::SharedDataFile(name)) GTEST_SKIP() << testing::MissingSharedData(name);
  }
  testing::TempDir dir;
  const auto result =
      RunTool("evaluate", "joints --truth '" + testing::SharedDataFile(truth)->string() + "' --pred '" +
                              testing::SharedDataFile(deep_prior)->string() + "' --pred '" +
                              testing::SharedDataFile(paper)->string() + "' --camera nyu --plot " +
                              (dir / "plot.png").string() + " --report " + (dir / "report.json").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_NE(result.stdout_text.find("7.348"), std::string::npos) << result.stdout_text;
  const nlohmann::json report = nlohmann::json::parse(ReadFileText(dir / "report.json"));
  ASSERT_EQ(report["predictions"].size(), 2u);
  EXPECT_NEAR(report["predictions"][0]["mean_error_mm"].get<double>(), 7.35, 0.005);
  EXPECT_EQ(report["predictions"][0]["frames"], 2000);
  EXPECT_NEAR(report["predictions"][1]["mean_error_px"].get<double>(), 6.02, 0.005);
  EXPECT_FALSE(report["predictions"][1].contains("mean_error_mm"));
  EXPECT_FALSE(ReadPng(dir / "plot.png").empty());
}

// An output path that is a device is written through, never replaced by a regular file (as root a
// rename would replace /dev/null).
TEST(EvaluateTool, AReportToADeviceLeavesTheDevice) {
  const std::string truth = "nyu/nyu_test_groundtruth_label_0001-2000.txt";
  if (!testing::SharedDataFile(truth)) GTEST_SKIP() << testing::MissingSharedData(truth);
  const std::string labels = testing::SharedDataFile(truth)->string();
  const auto result = RunTool("evaluate", "joints --truth '" + labels + "' --pred '" + labels +
                                              "' --camera nyu --report /dev/null --plot /dev/null");
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
}

TEST(EvaluateTool, BadInputIsOneLineAndNonZeroExit) {
  testing::TempDir dir;
  testing::WriteBytes(dir / "truth.txt", std::string(41, '1') + "\n");
  testing::WriteBytes(dir / "pred.txt", "1 2 3\n");
  const auto result = RunTool("evaluate", "joints --truth " + (dir / "truth.txt").string() + " --pred " +
                                              (dir / "pred.txt").string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(CountLines(result.stderr_text), 1) << result.stderr_text;
  EXPECT_EQ(result.stderr_text.rfind("evaluate: error: ", 0), 0u) << result.stderr_text;
  EXPECT_NE(result.stderr_text.find("truth.txt"), std::string::npos) << result.stderr_text;

  const auto missing = RunTool("evaluate", "joints --truth /no/such/file.txt --pred /no/such/pred.txt");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.stderr_text.find("/no/such/file.txt"), std::string::npos) << missing.stderr_text;

  const auto no_subcommand = RunTool("evaluate", "");
  EXPECT_NE(no_subcommand.exit_code, 0);
}

TEST(EvaluateTool, FailedRunKeepsAnExistingReport) {
  testing::TempDir dir;
  WriteFileAtomically(dir / "report.json", std::string_view("{\"old\": true}\n"));
  testing::WriteBytes(dir / "truth.txt", "1 2 3\n");
  const auto result = RunTool("evaluate", "joints --truth " + (dir / "truth.txt").string() + " --pred " +
                                              (dir / "truth.txt").string() + " --report " +
                                              (dir / "report.json").string());
  EXPECT_NE(result.exit_code, 0);
  EXPECT_EQ(ReadFileText(dir / "report.json"), "{\"old\": true}\n");
}

}  // namespace
}  // namespace handpose
