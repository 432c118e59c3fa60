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
                                                 (data / "coefficients.txt").string() + budget + " --scale 0.9 --report " +
                                                 (dir / "report.json").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json report = nlohmann::json::parse(ReadFileText(dir / "report.json"));
  EXPECT_EQ(report["frames_fitted"], 2);
  EXPECT_TRUE(report["complete"].get<bool>());
  // The shipped forest found the masks, and the hand was fitted at the given scale, not synth's true one.
  const nlohmann::json fit_report = nlohmann::json::parse(ReadFileText(fitted / "fit_report.json"));
  EXPECT_EQ(fit_report["shape_source"], "given");
  EXPECT_EQ(fit_report["shapes"][0]["scale"].get<double>(), 0.9);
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
  // The true masks and shape, asked for by name; a shape file; shards that are not k/N.
  const std::string base = "--data " + data.string() + " --init " + (data / "coefficients.txt").string() + budget;
  const auto oracle = RunTool("fit-dataset", base + " --frames 1 --dataset-masks --oracle-shape --out " + (dir / "oracle").string());
  ASSERT_EQ(oracle.exit_code, 0) << oracle.stderr_text;
  const nlohmann::json manifest = nlohmann::json::parse(ReadFileText(data / "manifest.json"));
  const nlohmann::json oracle_report = nlohmann::json::parse(ReadFileText(dir / "oracle" / "fit_report.json"));
  EXPECT_EQ(oracle_report["shapes"][0]["scale"], manifest["users"][0]["scale"]);
  EXPECT_NE(oracle_report["shape_source"].get<std::string>().find("oracle"), std::string::npos);
  testing::WriteBytes(dir / "shape.json", R"({"scale": 1.2, "finger_lengths": [1, 1, 1, 1.1, 1]})");
  const auto shaped = RunTool("fit-dataset", base + " --frames 1 --dataset-masks --shape " + (dir / "shape.json").string() +
                                                 " --out " + (dir / "shaped").string());
  ASSERT_EQ(shaped.exit_code, 0) << shaped.stderr_text;
  const nlohmann::json shaped_report = nlohmann::json::parse(ReadFileText(dir / "shaped" / "fit_report.json"));
  EXPECT_EQ(shaped_report["shapes"][0]["scale"].get<double>(), 1.2);
  EXPECT_EQ(shaped_report["shapes"][0]["finger_lengths"][3].get<double>(), 1.1);
  testing::WriteBytes(dir / "bad_shape.json", R"({"scale": 9, "finger_lengths": [1, 1, 1, 1, 1]})");
  const auto bad_shape = RunTool("fit-dataset", base + " --shape " + (dir / "bad_shape.json").string() + " --out " + (dir / "bad").string());
  EXPECT_EQ(bad_shape.exit_code, 1);
  EXPECT_NE(bad_shape.stderr_text.find("bad_shape.json: scale must lie in [0.25, 4]"), std::string::npos) << bad_shape.stderr_text;
  const auto both = RunTool("fit-dataset", base + " --oracle-shape --scale 1.1 --out " + (dir / "bad").string());
  EXPECT_EQ(both.exit_code, 1);
  EXPECT_NE(both.stderr_text.find("excludes"), std::string::npos) << both.stderr_text;
  for (const char* shard : {"1/2junk", "3/2", "0/1", "x"}) {
    const auto bad_shard = RunTool("fit-dataset", base + " --shard " + shard + " --out " + (dir / "bad").string());
    EXPECT_EQ(bad_shard.exit_code, 1) << shard;
    EXPECT_NE(bad_shard.stderr_text.find("--shard must be k/N"), std::string::npos) << bad_shard.stderr_text;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "bad" / "fit_report.json"));
}

}  // namespace
}  // namespace handpose
