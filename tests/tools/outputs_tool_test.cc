// Every tool's outputs are checked before any work: an output that is one of the run's inputs (or a
// file of an input dataset) is refused with one line naming it, the input untouched; an output that is
// a folder is refused before anything is written; and a run that fails leaves its existing report as
// it was.
#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "handpose/core/file_io.h"
#include "testing/temp_dir.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

using testing::RunTool;

struct Case {
  std::string tool;
  // {IN}: an existing file of arbitrary bytes; {DIR}: an existing (empty) folder; {OUT}: a path in the
  // temporary folder that does not exist; {T}: the temporary folder.
  std::string arguments;
};

std::string Expand(std::string text, const std::filesystem::path& root) {
  const std::vector<std::pair<std::string, std::string>> names = {
      {"{IN}", (root / "dir" / "depth_1_0000001.png").string()},
      {"{DIR}", (root / "dir").string()},
      {"{OUT}", (root / "new").string()},
      {"{T}", root.string()}};
  for (const auto& [name, value] : names) {
    for (std::size_t at = text.find(name); at != std::string::npos; at = text.find(name)) text.replace(at, name.size(), value);
  }
  return text;
}

std::set<std::string> Listing(const std::filesystem::path& root) {
  std::set<std::string> names;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) names.insert(entry.path().string());
  return names;
}

int CountLines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

// One input file, {DIR}/depth_1_0000001.png (a dataset file name, so that it is also a file of {DIR}),
// given again as an output.
const std::vector<Case> kOutputIsInput = {
    {"evaluate", "joints --truth {IN} --pred {IN} --report {IN}"},
    {"evaluate", "joints --truth {IN} --pred {IN} --plot {IN}"},
    {"evaluate", "segmentation --forest {IN} --data {DIR} --report {IN}"},
    {"evaluate", "fit --truth {DIR} --pred {DIR} --report {IN}"},
    {"evaluate", "heatmaps --data {DIR} --convnet {IN} --report {IN}"},
    {"convert-convnet", "--in {IN} --out {IN}"},
    {"calibrate", "--data {DIR} --init {IN} --out {IN}"},
    {"calibrate", "--data {DIR} --out {T}/rig.json --report {IN}"},
    {"fit-dataset", "--data {DIR} --init {IN} --out {OUT} --report {IN}"},
    {"fit-dataset", "--data {DIR} --init {IN} --out {IN}"},
    {"fit-keypoints", "--labels {IN} --out {IN}"},
    {"fit-keypoints", "--labels {IN} --out {OUT} --report {IN}"},
    {"hand-model", "info --model {IN} --report {IN}"},
    {"hand-model", "pose --coeffs {IN} --out {IN}"},
    {"hand-model", "overlap --coeffs {IN} --report {IN}"},
    {"hand-model", "decimate --model {IN} --out {IN}"},
    {"hand-model", "fit-keypoints --labels {IN} --coeffs {IN}"},
    {"label-hands", "--data {DIR} --report {IN}"},
    {"segment", "--input {IN} --out {IN}"},
    {"synth", "--out {OUT} --example-poses {IN} --report {IN}"},
    {"synth", "--out {IN} --frames 1"},
    {"train-forest", "--data {DIR} --out {IN}"},
    {"train-forest", "--data {DIR} --out {T}/forest.bin --report {IN}"},
    {"train-convnet", "--data {DIR} --val {DIR} --init {IN} --out {IN}"},
    {"train-convnet", "--data {DIR} --val {DIR} --out {IN}"},
    {"track", "--input {DIR} --keypoints {IN} --out {IN}"},
    {"track", "--input {DIR} --out {OUT} --report {IN}"},
};

TEST(OutputsTool, AnOutputThatIsAnInputIsRefusedAndTheInputKept) {
  for (const Case& c : kOutputIsInput) {
    SCOPED_TRACE(c.tool + " " + c.arguments);
    testing::TempDir dir;
    std::filesystem::create_directories(dir / "dir");
    const std::filesystem::path input = dir / "dir" / "depth_1_0000001.png";
    const std::string bytes = "not a real file, and it must stay as it is\n";
    testing::WriteBytes(input, bytes);
    const std::set<std::string> before = Listing(dir.path());
    const auto result = RunTool(c.tool, Expand(c.arguments, dir.path()));
    EXPECT_EQ(result.exit_code, 1);
    EXPECT_EQ(result.stderr_text.rfind(c.tool + ": error: ", 0), 0u) << result.stderr_text;
    EXPECT_EQ(CountLines(result.stderr_text), 1) << result.stderr_text;
    EXPECT_NE(result.stderr_text.find(input.string()), std::string::npos) << result.stderr_text;
    EXPECT_EQ(ReadFileText(input), bytes);
    EXPECT_EQ(Listing(dir.path()), before);
  }
}

// A file output that is a folder: refused before any work (nothing is written, not even a folder).
const std::vector<Case> kOutputIsFolder = {
    {"evaluate", "joints --truth {IN} --pred {IN} --report {DIR}"},
    {"evaluate", "segmentation --data {DIR} --report {DIR}"},
    {"convert-convnet", "--in {IN} --out {DIR}"},
    {"calibrate", "--data {DIR} --out {DIR}"},
    {"fit-dataset", "--data {DIR} --init {IN} --out {OUT} --report {DIR}"},
    {"fit-keypoints", "--labels {IN} --out {DIR}"},
    {"fit-keypoints", "--labels {IN} --out {OUT} --report {DIR}"},
    {"hand-model", "pose --coeffs {IN} --out {DIR}"},
    {"hand-model", "fit-keypoints --labels {IN} --coeffs {DIR}"},
    {"label-hands", "--data {DIR} --report {DIR}"},
    {"make-hand-model", "--out {DIR}"},
    {"synth", "--out {OUT} --frames 1 --report {DIR}"},
    {"train-forest", "--data {DIR} --out {DIR}"},
    {"train-convnet", "--data {DIR} --val {DIR} --out {DIR}"},
    {"train-convnet", "--data {DIR} --val {DIR} --out {OUT} --curve {DIR}"},
    {"track", "--input {DIR} --out {DIR}"},
    {"track", "--input {DIR} --out {OUT} --report {DIR}"},
};

TEST(OutputsTool, AnOutputThatIsAFolderIsRefusedBeforeAnyWork) {
  for (const Case& c : kOutputIsFolder) {
    SCOPED_TRACE(c.tool + " " + c.arguments);
    testing::TempDir dir;
    std::filesystem::create_directories(dir / "dir");
    testing::WriteBytes(dir / "dir" / "depth_1_0000001.png", "bytes\n");
    const std::set<std::string> before = Listing(dir.path());
    const auto result = RunTool(c.tool, Expand(c.arguments, dir.path()));
    EXPECT_EQ(result.exit_code, 1);
    EXPECT_EQ(result.stderr_text.rfind(c.tool + ": error: ", 0), 0u) << result.stderr_text;
    EXPECT_EQ(CountLines(result.stderr_text), 1) << result.stderr_text;
    EXPECT_NE(result.stderr_text.find("is a directory"), std::string::npos) << result.stderr_text;
    EXPECT_EQ(Listing(dir.path()), before);
  }
}

// Two outputs on one path: refused before any work.
TEST(OutputsTool, TwoOutputsOnOnePathAreRefused) {
  testing::TempDir dir;
  const auto result = RunTool("make-hand-model", "--out " + (dir / "a.hand").string() + " --ply " + (dir / "a.hand").string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.stderr_text.rfind("make-hand-model: error: --ply ", 0), 0u) << result.stderr_text;
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

// Outputs that go beside the inputs under names no input has stay allowed: segment's masks into the
// folder it reads (the run then fails on the bytes that are not a PNG, not on the check).
TEST(OutputsTool, AnOutputFolderBesideTheInputsIsAllowed) {
  testing::TempDir dir;
  testing::WriteBytes(dir / "frame.png", "not a png\n");
  const auto result = RunTool("segment", "--input " + dir.path().string() + " --out " + dir.path().string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.stderr_text.find("would overwrite"), std::string::npos) << result.stderr_text;
  EXPECT_NE(result.stderr_text.find("frame.png"), std::string::npos) << result.stderr_text;
}

// A run that fails for a bad input leaves the report (and other outputs) of an earlier run as they were.
const std::vector<Case> kFailingRun = {
    {"evaluate", "joints --truth {IN} --pred {IN} --report {T}/report.json --plot {T}/other.png"},
    {"fit-keypoints", "--labels {IN} --out {T}/other.jsonl --report {T}/report.json"},
    {"hand-model", "overlap --coeffs {IN} --report {T}/report.json"},
    {"hand-model", "pose --coeffs {IN} --out {T}/other.ply --keypoints {T}/report.json"},
    {"hand-model", "fit-keypoints --labels {IN} --coeffs {T}/other.txt --report {T}/report.json"},
    {"convert-convnet", "--in {IN} --out {T}/report.json"},
};

TEST(OutputsTool, AFailedRunLeavesItsExistingReport) {
  for (const Case& c : kFailingRun) {
    SCOPED_TRACE(c.tool + " " + c.arguments);
    testing::TempDir dir;
    std::filesystem::create_directories(dir / "dir");
    testing::WriteBytes(dir / "dir" / "depth_1_0000001.png", "1 2 3 garbage\n");
    const std::string report = "{\"an\": \"earlier report\"}\n", other = "an earlier output\n";
    testing::WriteBytes(dir / "report.json", report);
    for (const char* name : {"other.png", "other.jsonl", "other.ply", "other.txt"}) testing::WriteBytes(dir / name, other);
    const auto result = RunTool(c.tool, Expand(c.arguments, dir.path()));
    EXPECT_EQ(result.exit_code, 1) << result.stdout_text;
    EXPECT_EQ(result.stderr_text.rfind(c.tool + ": error: ", 0), 0u) << result.stderr_text;
    EXPECT_EQ(ReadFileText(dir / "report.json"), report);
    for (const char* name : {"other.png", "other.jsonl", "other.ply", "other.txt"}) EXPECT_EQ(ReadFileText(dir / name), other) << name;
  }
}

}  // namespace
}  // namespace handpose
