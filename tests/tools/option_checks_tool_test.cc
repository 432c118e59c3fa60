#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "testing/temp_dir.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

using testing::RunTool;

// A run of a tool whose options fail to parse: the tool, the arguments after it, and what the one
// error line must name.
struct BadRun {
  std::string tool;
  std::string arguments;
  std::string names;
};

// Every file and folder under `folder`.
std::set<std::filesystem::path> Contents(const std::filesystem::path& folder) {
  std::set<std::filesystem::path> paths;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) paths.insert(entry.path());
  return paths;
}

// Runs each bad run in a folder holding an input file and an input folder (so that only the option
// under test is wrong) and checks the refusal: exit status 1, one line "<tool>: error: ..." naming
// what is wrong, nothing on stdout and nothing written.
void ExpectRefused(const std::vector<BadRun>& runs) {
  testing::TempDir dir;
  testing::WriteBytes(dir / "input.txt", "1 2 3\n");
  std::filesystem::create_directories(dir / "data");
  const std::set<std::filesystem::path> before = Contents(dir.path());
  const std::vector<std::pair<std::string, std::filesystem::path>> places = {
      {"{file}", dir / "input.txt"}, {"{data}", dir / "data"}, {"{out}", dir / "written"}};
  const auto expand = [&](std::string text) {
    for (const auto& [key, path] : places) {
      for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key)) {
        text.replace(at, key.size(), path.string());
      }
    }
    return text;
  };
  for (const BadRun& run : runs) {
    SCOPED_TRACE(run.tool + " " + run.arguments);
    const testing::CommandResult result = RunTool(run.tool, expand(run.arguments));
    EXPECT_EQ(result.exit_code, 1);
    EXPECT_EQ(std::count(result.stderr_text.begin(), result.stderr_text.end(), '\n'), 1) << result.stderr_text;
    EXPECT_EQ(result.stderr_text.rfind(run.tool + ": error: ", 0), 0u) << result.stderr_text;
    EXPECT_NE(result.stderr_text.find(run.names), std::string::npos) << result.stderr_text;
    EXPECT_EQ(result.stdout_text, "");
    EXPECT_EQ(Contents(dir.path()), before) << "a refused run wrote a file";
  }
}

// The arguments a tool needs besides the option under test ({file}: an existing file, {data}: an
// existing folder, {out}: a path that must stay unwritten).
std::string Required(const std::string& tool) {
  if (tool == "calibrate") return "--data {data} --out {out}";
  if (tool == "evaluate joints") return "joints --truth {file} --pred {file} --report {out}";
  if (tool == "evaluate segmentation") return "segmentation --data {data} --report {out}";
  if (tool == "evaluate fit") return "fit --truth {data} --pred {data} --report {out}";
  if (tool == "evaluate heatmaps") return "heatmaps --data {data} --report {out}";
  if (tool == "fit-dataset") return "--data {data} --out {out} --init {file}";
  if (tool == "fit-keypoints") return "--labels {file} --out {out}";
  if (tool == "hand-model pose") return "pose --coeffs {file} --out {out}";
  if (tool == "hand-model overlap") return "overlap --coeffs {file} --report {out}";
  if (tool == "hand-model decimate") return "decimate --out {out}";
  if (tool == "hand-model fit-keypoints") return "fit-keypoints --labels {file} --coeffs {out}";
  if (tool == "label-hands") return "--data {data} --out {out}";
  if (tool == "make-hand-model") return "--out {out}";
  if (tool == "segment") return "--input {data} --out {out}";
  if (tool == "synth") return "--out {out}";
  if (tool == "track") return "--input {data} --out {out}";
  if (tool == "train-convnet") return "--data {data} --val {data} --out {out}";
  if (tool == "train-forest") return "--data {data} --out {out}";
  ADD_FAILURE() << "no arguments for " << tool;
  return "";
}

// Numeric options that are NaN, infinite, out of their range, or counts far beyond any real run.
TEST(OptionChecks, BadNumbersAreRefusedAtParsingInOneLineNamingTheFlag) {
  struct BadValue {
    const char* tool;  // and its subcommand
    const char* flag;
    const char* value;
  };
  const BadValue values[] = {
      {"calibrate", "--stride", "0"},
      {"calibrate", "--frames", "1,-2"},
      {"calibrate", "--min-depth", "nan"},
      {"calibrate", "--max-depth", "-5"},
      {"calibrate", "--pivot", "inf"},
      {"calibrate", "--cameras", "4"},
      {"evaluate joints", "--view", "0"},
      {"evaluate joints", "--max-threshold-mm", "nan"},
      {"evaluate joints", "--max-threshold-mm", "1e12"},
      {"evaluate segmentation", "--stride", "0"},
      {"evaluate segmentation", "--threshold", "1"},
      {"evaluate segmentation", "--threshold", "nan"},
      {"evaluate segmentation", "--flood-max-steps", "-2"},
      {"evaluate segmentation", "--early-exit-probability", "-0.1"},
      {"evaluate fit", "--view", "-1"},
      {"evaluate heatmaps", "--worst-count", "0"},
      {"evaluate heatmaps", "--cameras", "0"},
      {"fit-dataset", "--scale", "nan"},
      {"fit-dataset", "--scale", "-1"},
      {"fit-dataset", "--frames", "-1"},
      {"fit-dataset", "--generations", "0"},
      {"fit-dataset", "--initial-scatter", "0"},
      {"fit-dataset", "--tile-size", "4"},
      {"fit-dataset", "--clamp-mm", "inf"},
      {"fit-dataset", "--finger-swarm", "2000000000"},
      {"fit-dataset", "--seed", "-1"},
      {"fit-keypoints", "--frames", "-1"},
      {"fit-keypoints", "--swarm-size", "1"},
      {"fit-keypoints", "--generations", "2000000000"},
      {"fit-keypoints", "--threads", "-1"},
      {"hand-model pose", "--scale", "0"},
      {"hand-model pose", "--scale", "nan"},
      {"hand-model pose", "--line", "0"},
      {"hand-model overlap", "--scale", "-1"},
      {"hand-model decimate", "--triangles", "0"},
      {"hand-model decimate", "--triangles", "2000000000"},
      {"hand-model fit-keypoints", "--frames", "-3"},
      {"label-hands", "--hue-tolerance", "nan"},
      {"label-hands", "--min-value", "1"},
      {"label-hands", "--camera", "0"},
      {"label-hands", "--flood-radius", "-1"},
      {"make-hand-model", "--voxel-mm", "0"},
      {"make-hand-model", "--voxel-mm", "nan"},
      {"make-hand-model", "--triangles", "2000000000"},
      {"segment", "--threshold", "nan"},
      {"segment", "--offset-scale", "0"},
      {"segment", "--median", "0"},
      {"synth", "--frames", "2000000000"},
      {"synth", "--frames", "0"},
      {"synth", "--frames", "nan"},
      {"synth", "--users", "0"},
      {"synth", "--max-rotation", "nan"},
      {"synth", "--example-digit-mix", "nan"},
      {"synth", "--min-thickness-mm", "-inf"},
      {"synth", "--wrist-margin-mm", "1e39"},
      {"synth", "--seed", "-1"},
      {"track", "--scale", "0"},
      {"track", "--scale", "nan"},
      {"track", "--frames", "-2"},
      {"track", "--frames", "0"},
      {"track", "--particles", "0"},
      {"track", "--lookup-window", "0"},
      {"track", "--agreement-tolerance", "nan"},
      {"track", "--peak-threshold", "nan"},
      {"track", "--refine-points", "2000000000"},
      {"train-convnet", "--learning-rate", "nan"},
      {"train-convnet", "--learning-rate", "-1"},
      {"train-convnet", "--epochs", "0"},
      {"train-convnet", "--batch", "2000000000"},
      {"train-convnet", "--dropout", "nan"},
      {"train-convnet", "--momentum", "1"},
      {"train-convnet", "--threads", "-1"},
      {"train-forest", "--pixels-per-image", "0"},
      {"train-forest", "--trees", "0"},
      {"train-forest", "--trees", "2000000000"},
      {"train-forest", "--background-per-hand", "inf"},
      {"train-forest", "--memory-budget-mb", "nan"},
      {"train-forest", "--near-background-share", "2"},
  };
  std::vector<BadRun> runs;
  for (const BadValue& bad : values) {
    const std::string tool(bad.tool);
    runs.push_back({tool.substr(0, tool.find(' ')), Required(tool) + " " + bad.flag + " " + bad.value,
                    std::string(bad.flag) + ": "});
  }
  ExpectRefused(runs);
}

// Parse errors of other kinds are the same one line (CLI11 alone adds "Run with --help ...").
TEST(OptionChecks, OtherParseErrorsAreOneLine) {
  ExpectRefused({{"synth", Required("synth") + " --no-such-flag", "--no-such-flag"},
                 {"synth", "--frames 3", "--out"},
                 {"synth", Required("synth") + " --frames", "--frames"},
                 {"train-forest", Required("train-forest") + " --trees 2.5", "--trees"},
                 {"convert-convnet", "--out {out}", "--in"},
                 {"hand-model", "", "subcommand"},
                 {"evaluate", "joints --pred {file}", "--truth"}});
}

TEST(OptionChecks, HelpStillExitsZero) {
  for (const char* arguments : {"--help", "-h"}) {
    const testing::CommandResult result = RunTool("synth", arguments);
    EXPECT_EQ(result.exit_code, 0) << result.stderr_text;
    EXPECT_NE(result.stdout_text.find("--frames"), std::string::npos) << result.stdout_text;
    EXPECT_EQ(result.stderr_text, "");
  }
  const testing::CommandResult sub = RunTool("evaluate", "joints --help");
  EXPECT_EQ(sub.exit_code, 0) << sub.stderr_text;
  EXPECT_NE(sub.stdout_text.find("--max-threshold-mm"), std::string::npos) << sub.stdout_text;
}

}  // namespace
}  // namespace handpose
