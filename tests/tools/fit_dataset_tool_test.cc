#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "handpose/core/file_io.h"
#include "testing/temp_dir.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

using testing::RunTool;

// A two-frame sequence fitted with a tiny budget from its own truth, then evaluated; and the errors
// a user meets first.
TEST(FitDatasetTool, FitsASynthSequenceAndEvaluateReadsIt) {
  testing::TempDir dir;
  const std::filesystem::path data = dir / "data", fitted = dir / "fit";
  const auto synth = RunTool("synth", "--out " + data.string() + " --frames 2 --sequence --seed 3");
  ASSERT_EQ(synth.exit_code, 0) << synth.stderr_text;
  // One camera: no finger restarts (fit-dataset's finger_restart_min_cameras).
  const std::string budget = " --generations 2 --global-generations 2 --simplex-evaluations 50";
  const auto result = RunTool("fit-dataset", "--data " + data.string() + " --out " + fitted.string() + " --init " +
                                                 (data / "coefficients.txt").string() + budget + " --report " +
                                                 (dir / "report.json").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json report = nlohmann::json::parse(ReadFileText(dir / "report.json"));
  EXPECT_EQ(report["frames_fitted"], 2);
  EXPECT_TRUE(report["complete"].get<bool>());
  const nlohmann::json frame = nlohmann::json::parse(ReadFileText(fitted / "fit" / "frame_0000002.json"));
  EXPECT_EQ(frame["coefficients"].size(), 42u);
  for (const char* share : {"start_hidden_fraction", "hidden_fraction"}) {
    EXPECT_GE(frame[share].get<double>(), 0.0) << share;
    EXPECT_LE(frame[share].get<double>(), 1.0) << share;
  }
  const auto evaluation = RunTool("evaluate", "fit --truth " + data.string() + " --pred " + fitted.string());
  ASSERT_EQ(evaluation.exit_code, 0) << evaluation.stderr_text;
  EXPECT_NE(evaluation.stdout_text.find("mean keypoint error"), std::string::npos) << evaluation.stdout_text;

  // A start file of 41 numbers: the error names the file.
  {
    std::ofstream init(dir / "init41.txt");
    for (int i = 0; i < 41; ++i) init << "0 ";
    init << "\n";
  }
  const auto short_init = RunTool("fit-dataset", "--data " + data.string() + " --out " + (dir / "bad").string() +
                                                     " --init " + (dir / "init41.txt").string() + budget);
  EXPECT_NE(short_init.exit_code, 0);
  EXPECT_NE(short_init.stderr_text.find("init41.txt"), std::string::npos) << short_init.stderr_text;
  // A share outside [0, 1]: refused at parsing, naming the flag.
  const auto bad_share = RunTool("fit-dataset", "--data " + data.string() + " --out " + (dir / "bad").string() +
                                                    " --init " + (data / "coefficients.txt").string() +
                                                    " --finger-restart-max-hidden 1.5");
  EXPECT_EQ(bad_share.exit_code, 1);
  EXPECT_NE(bad_share.stderr_text.find("--finger-restart-max-hidden"), std::string::npos) << bad_share.stderr_text;
}

}  // namespace
}  // namespace handpose
