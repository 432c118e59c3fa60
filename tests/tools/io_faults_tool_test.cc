// The tools when the disk fails them. Each long job runs out of space part-way (a small tmpfs, at two
// fill points), then runs again once there is room: the failed run ends with one error line naming
// the file that could not be written, exit status 1 and no signal; every output it had written is
// whole and no temporary is left behind; and the rerun resumes to the outputs of an uninterrupted run.
// Every tool's outputs sent into a read-only folder are refused the same way before any work, with
// nothing written; every tool's outputs on a full disk end in the same one line, the earlier output
// of that name whole.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "handpose/core/file_io.h"
#include "testing/small_filesystem.h"
#include "testing/temp_dir.h"
#include "tools/long_jobs.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

using testing::RunTool;
using testing::SmallFilesystem;
using testing::StartTool;
using testing::WaitForTool;

std::uintmax_t BytesUnder(const std::filesystem::path& folder) {
  std::uintmax_t bytes = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file()) bytes += entry.file_size();
  }
  return bytes;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The lines of a tool's stderr that are not its progress ("tool k/n (p%) ...").
std::vector<std::string> MessageLines(const std::string& tool, const std::string& text) {
  std::vector<std::string> lines;
  for (const std::string& line : Lines(text)) {
    const bool progress = line.rfind(tool + " ", 0) == 0 && line.find('%') != std::string::npos;
    if (!progress) lines.push_back(line);
  }
  return lines;
}

// Expects one error line, "<tool>: error: ...", naming a path under folder and the reason, and nothing
// else that looks like an error or a crash. The line goes into the test's properties (key) for the
// table in docs/results.md, "Reliability".
void ExpectOneErrorLine(const std::string& tool, const std::string& text, const std::filesystem::path& folder,
                        const std::string& reason, const std::string& key) {
  int errors = 0;
  for (const std::string& line : MessageLines(tool, text)) {
    if (line.find("error") == std::string::npos && line.find("terminate") == std::string::npos &&
        line.find("Sanitizer") == std::string::npos) {
      continue;
    }
    ++errors;
    EXPECT_EQ(line.rfind(tool + ": error: ", 0), 0u) << line;
    EXPECT_NE(line.find(folder.string() + "/"), std::string::npos) << line;
    EXPECT_NE(line.find(reason), std::string::npos) << line;
    ::testing::Test::RecordProperty(key, line);
  }
  EXPECT_EQ(errors, 1) << text;
}

class DiskFullTool : public ::testing::TestWithParam<std::string> {};

TEST_P(DiskFullTool, StopsWithOneClearLineAndResumesOnceThereIsRoom) {
  const std::string& tool = GetParam();
  testing::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(testing::MakeLongJobInputs(tool, dir.path()));
  // Every run writes at the same paths (outputs may name them): the reference's are moved aside.
  const std::filesystem::path disk = dir / "disk", out = disk / "out", reference = dir / "reference", log = dir / "log";
  const std::vector<std::string> arguments = testing::LongJobArguments(tool, dir.path(), out);
  std::filesystem::create_directories(out);
  ASSERT_EQ(WaitForTool(StartTool(tool, arguments, log)), 0) << ReadFileText(log);
  std::filesystem::rename(out, reference);
  const std::uintmax_t bytes = BytesUnder(reference);
  for (const double share : {0.3, 0.7}) {
    const std::string context = "with room for " + std::to_string(share) + " of the " + std::to_string(bytes) + " bytes";
    SmallFilesystem small;
    const std::string why = small.Mount(disk, static_cast<std::size_t>(share * static_cast<double>(bytes)));
    if (!why.empty()) GTEST_SKIP() << why;
    std::filesystem::create_directories(out);
    const int status = WaitForTool(StartTool(tool, arguments, log));
    const std::string text = ReadFileText(log);
    ASSERT_EQ(status, 1) << context << "\n" << text;
    ExpectOneErrorLine(tool, text, out, "No space left on device", "error_at_" + std::to_string(static_cast<int>(share * 100)));
    testing::ExpectNoTemporaries(out, context);
    for (const std::string& name : testing::FinalFiles(out)) {
      EXPECT_EQ(testing::WholeFileProblem(out / name), "") << name << " is damaged " << context;
    }
    small.Resize(4 * bytes + (64 << 20));
    ASSERT_EQ(WaitForTool(StartTool(tool, arguments, log)), 0) << context << "\n" << ReadFileText(log);
    testing::ExpectSameOutputs(tool, reference, out, context);
  }
}

INSTANTIATE_TEST_SUITE_P(LongJobs, DiskFullTool, ::testing::ValuesIn(testing::LongJobTools()),
                         testing::LongJobTestName);

// Each tool's outputs, one a case, in {RO} (a read-only folder); {IN} is an input file of arbitrary
// bytes and {DIR} an input folder holding it: the output check comes before any input is read.
struct Case {
  std::string tool;
  std::string arguments;
};

const std::vector<Case> kOutputs = {
    {"calibrate", "--data {DIR} --out {RO}/rig.json"},
    {"calibrate", "--data {DIR} --out {T}/rig.json --report {RO}/report.json"},
    {"convert-convnet", "--in {IN} --out {RO}/convnet.bin"},
    {"evaluate", "joints --truth {IN} --pred {IN} --report {RO}/report.json"},
    {"evaluate", "joints --truth {IN} --pred {IN} --plot {RO}/plot.png"},
    {"evaluate", "segmentation --forest {IN} --data {DIR} --report {RO}/report.json"},
    {"evaluate", "fit --truth {DIR} --pred {DIR} --report {RO}/report.json"},
    {"evaluate", "heatmaps --data {DIR} --convnet {IN} --report {RO}/report.json"},
    {"fit-dataset", "--data {DIR} --init {IN} --out {RO}/fit"},
    {"fit-dataset", "--data {DIR} --init {IN} --out {T}/fit --report {RO}/report.json"},
    {"fit-keypoints", "--labels {IN} --out {RO}/poses.jsonl"},
    {"fit-keypoints", "--labels {IN} --out {T}/poses.jsonl --report {RO}/report.json"},
    {"hand-model", "info --model {IN} --report {RO}/info.json"},
    {"hand-model", "pose --coeffs {IN} --out {RO}/pose.ply"},
    {"hand-model", "pose --coeffs {IN} --out {T}/pose.ply --keypoints {RO}/keypoints.json"},
    {"hand-model", "overlap --coeffs {IN} --report {RO}/overlap.json"},
    {"hand-model", "decimate --model {IN} --out {RO}/small.hand"},
    {"hand-model", "fit-keypoints --labels {IN} --coeffs {RO}/coefficients.txt"},
    {"label-hands", "--data {DIR} --out {RO}/masks"},
    {"label-hands", "--data {DIR} --report {RO}/report.json"},
    {"make-hand-model", "--out {RO}/hand.hand"},
    {"segment", "--input {IN} --out {RO}/masks"},
    {"synth", "--out {RO}/data --frames 1"},
    {"synth", "--out {T}/data --frames 1 --report {RO}/report.json"},
    {"train-forest", "--data {DIR} --out {RO}/forest.bin"},
    {"train-forest", "--data {DIR} --out {T}/forest.bin --report {RO}/report.json"},
    {"train-convnet", "--data {DIR} --val {DIR} --out {RO}/convnet.bin"},
    {"train-convnet", "--data {DIR} --val {DIR} --out {T}/convnet.bin --curve {RO}/curve.csv"},
    {"track", "--input {DIR} --out {RO}/poses.jsonl"},
    {"track", "--input {DIR} --out {T}/poses.jsonl --viz {RO}/viz"},
    {"track", "--input {DIR} --out {T}/poses.jsonl --report {RO}/report.json"},
};

std::string Expand(std::string text, const std::filesystem::path& root, const std::filesystem::path& read_only) {
  const std::vector<std::pair<std::string, std::string>> names = {
      {"{IN}", (root / "dir" / "depth_1_0000001.png").string()},
      {"{DIR}", (root / "dir").string()},
      {"{RO}", read_only.string()},
      {"{T}", root.string()}};
  for (const auto& [name, value] : names) {
    for (std::size_t at = text.find(name); at != std::string::npos; at = text.find(name)) text.replace(at, name.size(), value);
  }
  return text;
}

TEST(ReadOnlyOutputsTool, EveryOutputInAReadOnlyFolderIsRefusedBeforeAnyWork) {
  testing::TempDir dir;
  SmallFilesystem small;
  const std::string why = small.Mount(dir / "ro", 1 << 20);
  if (!why.empty()) GTEST_SKIP() << why;
  small.SetReadOnly(true);
  std::filesystem::create_directories(dir / "dir");
  testing::WriteBytes(dir / "dir" / "depth_1_0000001.png", "not a real file\n");
  for (std::size_t k = 0; k < kOutputs.size(); ++k) {
    const Case& c = kOutputs[k];
    SCOPED_TRACE(c.tool + " " + c.arguments);
    const auto result = RunTool(c.tool, Expand(c.arguments, dir.path(), small.path()));
    EXPECT_EQ(result.exit_code, 1) << result.stdout_text;
    ExpectOneErrorLine(c.tool, result.stderr_text, small.path(), "Read-only file system", "case_" + std::to_string(k + 1));
    EXPECT_TRUE(std::filesystem::is_empty(small.path()));
    // Nothing beside the inputs either: the run stopped before any work.
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path())) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"dir", "ro"}));
    EXPECT_EQ(ReadFileText(dir / "dir" / "depth_1_0000001.png"), "not a real file\n");
  }
}

// Each tool's outputs, one a case, into {FULL} (a full disk) from real inputs: {S} is a one-frame
// three-camera synthetic dataset with colour. An earlier output of the same name must stay whole.
const std::vector<Case> kOutputsOnAFullDisk = {
    {"make-hand-model", "--out {FULL}/out.hand"},
    {"hand-model", "info --report {FULL}/out.json"},
    {"hand-model", "pose --coeffs {S}/coefficients.txt --out {FULL}/out.ply"},
    {"hand-model", "pose --coeffs {S}/coefficients.txt --out {T}/pose.ply --keypoints {FULL}/out.json"},
    {"hand-model", "overlap --coeffs {S}/coefficients.txt --report {FULL}/out.json"},
    {"hand-model", "decimate --triangles 500 --out {FULL}/out.hand"},
    {"evaluate", "joints --truth {S}/joint_data.mat --pred {S}/joint_data.mat --report {FULL}/out.json"},
    {"evaluate", "joints --truth {S}/joint_data.mat --pred {S}/joint_data.mat --plot {FULL}/out.png"},
    {"evaluate", "segmentation --data {S} --report {FULL}/out.json"},
    {"evaluate", "fit --truth {S} --pred {S} --report {FULL}/out.json"},
    {"fit-keypoints", "--labels {S}/joint_data.mat --out {FULL}/out.jsonl"},
    {"fit-keypoints", "--labels {S}/joint_data.mat --out {T}/poses.jsonl --report {FULL}/out.json"},
    {"calibrate", "--data {S} --out {FULL}/out.json"},
    {"label-hands", "--data {S} --out {FULL}"},
    {"segment", "--input {S}/depth_1_0000001.png --out {FULL}"},
    {"synth", "--out {FULL}/synth --frames 1"},
    {"synth", "--out {T}/synth --frames 1 --report {FULL}/out.json"},
    {"track", "--input {S} --out {FULL}/out.jsonl"},
    {"track", "--input {S} --out {T}/poses.jsonl --report {FULL}/out.json"},
    {"track", "--input {S} --out {T}/poses.jsonl --viz {FULL}"},
};

// Fills a mounted file system: a file of zeros written until the disk is full.
void Fill(const std::filesystem::path& folder) {
  const std::vector<char> zeros(4096, 0);
  std::FILE* file = std::fopen((folder / "filler").c_str(), "wb");
  ASSERT_NE(file, nullptr);
  while (std::fwrite(zeros.data(), 1, zeros.size(), file) == zeros.size() && std::fflush(file) == 0) {
  }
  std::fclose(file);
}

TEST(FullDiskOutputsTool, EveryOutputOnAFullDiskIsOneClearLineAndTheEarlierOutputStays) {
  testing::TempDir dir;
  const auto synth = RunTool("synth", "--out " + (dir / "s").string() + " --frames 1 --cameras 3 --color --seed 1");
  ASSERT_EQ(synth.exit_code, 0) << synth.stderr_text;
  const std::string earlier = "an earlier output, which must stay as it is\n";
  for (std::size_t k = 0; k < kOutputsOnAFullDisk.size(); ++k) {
    const Case& c = kOutputsOnAFullDisk[k];
    SCOPED_TRACE(c.tool + " " + c.arguments);
    SmallFilesystem small;
    const std::string why = small.Mount(dir / "full", 256 << 10);
    if (!why.empty()) GTEST_SKIP() << why;
    for (const char* name : {"out.hand", "out.json", "out.ply", "out.png", "out.jsonl"}) {
      testing::WriteBytes(small.path() / name, earlier);
    }
    ASSERT_NO_FATAL_FAILURE(Fill(small.path()));
    std::string arguments = c.arguments;
    for (const auto& [name, value] : std::vector<std::pair<std::string, std::string>>{
             {"{FULL}", small.path().string()}, {"{S}", (dir / "s").string()}, {"{T}", dir.path().string()}}) {
      for (std::size_t at = arguments.find(name); at != std::string::npos; at = arguments.find(name)) {
        arguments.replace(at, name.size(), value);
      }
    }
    const auto result = RunTool(c.tool, arguments);
    EXPECT_EQ(result.exit_code, 1) << result.stdout_text;
    ExpectOneErrorLine(c.tool, result.stderr_text, small.path(), "No space left on device", "case_" + std::to_string(k + 1));
    for (const char* name : {"out.hand", "out.json", "out.ply", "out.png", "out.jsonl"}) {
      EXPECT_EQ(ReadFileText(small.path() / name), earlier) << name;
    }
    testing::ExpectNoTemporaries(small.path(), c.tool + " " + c.arguments);
  }
}

}  // namespace
}  // namespace handpose
