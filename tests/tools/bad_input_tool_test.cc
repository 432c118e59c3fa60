// The bad-input table: every input file of every tool, given missing, empty, truncated, of the wrong
// kind, with NaN or infinite or overflowing numbers (text and JSON), as a depth image of the wrong
// size, bit depth or kind, and as a camera with a zero or negative focal length. Each run must end
// with exit status 1 and one error line, "<tool>: error: ...", that names the bad file; nothing may be
// written. With HANDPOSE_BAD_INPUT_TABLE=FILE each suite appends its rows (input, case, message) to
// FILE as Markdown, the table of docs/results.md, "Reliability".
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "handpose/core/file_io.h"
#include "handpose/core/png_io.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

using testing::RunTool;

// What an input file holds, which decides its bad cases.
enum class Kind { kDepth, kCamera, kRig, kJointsText, kJointMat, kPoses, kShape, kArchitecture, kForest, kConvNet, kHand };

struct Input {
  std::string tool;  // the tool, and its subcommand where it has them
  // The command line; {F} is the bad file, {S} a good three-camera synthetic dataset, {T} a scratch
  // folder. A {D} in place of {S} is a copy of it whose depth_1_0000001.png is the bad file.
  std::string arguments;
  Kind kind;
};

const std::vector<Input>& Inputs() {
  static const std::vector<Input> inputs = {
      {"track", "--input {F} --out {T}/poses.jsonl", Kind::kDepth},
      {"track", "--input {S}/depth_1_0000001.png --camera {F} --out {T}/poses.jsonl", Kind::kCamera},
      {"track", "--input {S}/depth_1_0000001.png --forest {F} --out {T}/poses.jsonl", Kind::kForest},
      {"track", "--input {S}/depth_1_0000001.png --convnet {F} --out {T}/poses.jsonl", Kind::kConvNet},
      {"track", "--input {S} --keypoints {F} --out {T}/poses.jsonl", Kind::kJointsText},
      {"track", "--input {S}/depth_1_0000001.png --model {F} --out {T}/poses.jsonl", Kind::kHand},
      {"segment", "--input {F} --out {T}/masks", Kind::kDepth},
      {"segment", "--input {S}/depth_1_0000001.png --camera {F} --out {T}/masks", Kind::kCamera},
      {"segment", "--input {S}/depth_1_0000001.png --forest {F} --out {T}/masks", Kind::kForest},
      {"evaluate joints", "--truth {F} --pred {S}/joint_data.mat", Kind::kJointsText},
      {"evaluate joints", "--truth {F} --pred {F}", Kind::kJointMat},
      {"evaluate joints", "--truth {S}/joint_data.mat --pred {S}/joint_data.mat --camera {F}", Kind::kCamera},
      {"evaluate segmentation", "--data {D}", Kind::kDepth},
      {"evaluate segmentation", "--data {S} --forest {F}", Kind::kForest},
      {"evaluate heatmaps", "--data {S} --convnet {F}", Kind::kConvNet},
      {"convert-convnet", "--in {F} --out {T}/out.bin", Kind::kConvNet},
      {"fit-keypoints", "--labels {F} --out {T}/poses.jsonl", Kind::kJointsText},
      {"fit-keypoints", "--labels {F} --out {T}/poses.jsonl", Kind::kJointMat},
      {"hand-model pose", "--coeffs {F} --out {T}/pose.ply", Kind::kPoses},
      {"hand-model info", "--model {F}", Kind::kHand},
      {"fit-dataset", "--data {S} --init {F} --dataset-masks --out {T}/fit", Kind::kPoses},
      {"fit-dataset", "--data {S} --init {S}/coefficients.txt --dataset-masks --shape {F} --out {T}/fit", Kind::kShape},
      {"fit-dataset", "--data {D} --init {S}/coefficients.txt --dataset-masks --out {T}/fit", Kind::kDepth},
      {"synth", "--out {T}/synth --frames 1 --camera {F}", Kind::kCamera},
      {"synth", "--out {T}/synth --frames 1 --example-poses {F}", Kind::kPoses},
      {"train-forest", "--data {D} --out {T}/forest.bin --trees 1 --height 4", Kind::kDepth},
      {"train-convnet", "--data {S} --val {S} --arch {F} --epochs 1 --out {T}/convnet.bin", Kind::kArchitecture},
      {"train-convnet", "--data {S} --val {S} --init {F} --epochs 1 --out {T}/convnet.bin", Kind::kConvNet},
      {"calibrate", "--data {S} --init {F} --out {T}/rig.json", Kind::kRig},
      {"calibrate", "--data {D} --out {T}/rig.json", Kind::kDepth},
  };
  return inputs;
}

struct BadCase {
  std::string name;
  std::string bytes;  // the bad file's bytes; unused for "missing"
};

std::string FirstNumberReplaced(const std::string& text, const std::string& by) {
  static const std::regex number("-?[0-9]+(\\.[0-9]+)?([eE][-+]?[0-9]+)?");
  std::smatch match;
  if (!std::regex_search(text, match, number)) return text;
  return text.substr(0, static_cast<std::size_t>(match.position(0))) + by +
         text.substr(static_cast<std::size_t>(match.position(0) + match.length(0)));
}

std::string PngBytes(const cv::Mat& image) {
  const testing::TempDir dir;
  WritePng(dir / "image.png", image);
  return ReadFileText(dir / "image.png");
}

std::string CorpusFile(const std::string& relative) {
  return ReadFileText(testing::SourceDir() / "fuzz" / "corpus" / relative);
}

// A good file of the kind, made by the project's writers (the fuzz seeds, the synthetic dataset).
std::string GoodFile(Kind kind, const std::filesystem::path& synth) {
  switch (kind) {
    case Kind::kDepth: return ReadFileText(synth / "depth_1_0000001.png");
    case Kind::kCamera: return CorpusFile("camera_file_fuzzer/camera.json");
    case Kind::kRig: return ReadFileText(synth / "cameras.json");
    case Kind::kJointsText: return CorpusFile("joints_text_fuzzer/joints.txt");
    case Kind::kJointMat: return ReadFileText(synth / "joint_data.mat");
    case Kind::kPoses: return ReadFileText(synth / "coefficients.txt");
    case Kind::kShape: return CorpusFile("hand_shape_file_fuzzer/shape.json");
    case Kind::kArchitecture: return CorpusFile("network_architecture_fuzzer/small.json");
    case Kind::kForest: return CorpusFile("forest_file_fuzzer/forest.bin");
    case Kind::kConvNet: return CorpusFile("convnet_file_fuzzer/float32.bin");
    case Kind::kHand: return CorpusFile("hand_model_file_fuzzer/hand.hand");
  }
  return "";
}

// The bad file's name: what a good file of the kind is called (the tools tell some kinds by it).
std::string FileName(Kind kind) {
  switch (kind) {
    case Kind::kDepth: return "depth.png";
    case Kind::kCamera: return "camera.json";
    case Kind::kRig: return "cameras.json";
    case Kind::kJointsText: return "joints.txt";
    case Kind::kJointMat: return "joint_data.mat";
    case Kind::kPoses: return "poses.txt";
    case Kind::kShape: return "shape.json";
    case Kind::kArchitecture: return "arch.json";
    case Kind::kForest: return "forest.bin";
    case Kind::kConvNet: return "convnet.bin";
    case Kind::kHand: return "hand.hand";
  }
  return "";
}

// The flag that takes the bad file (the token before {F} or {D}).
std::string InputFlag(const std::string& arguments) {
  std::size_t at = arguments.find("{F}");
  if (at == std::string::npos) at = arguments.find("{D}");
  const std::size_t end = arguments.rfind(' ', at);
  const std::size_t begin = arguments.rfind(' ', end - 1);
  return arguments.substr(begin == std::string::npos ? 0 : begin + 1, end - (begin == std::string::npos ? 0 : begin + 1));
}

bool IsText(Kind kind) {
  return kind == Kind::kCamera || kind == Kind::kRig || kind == Kind::kJointsText || kind == Kind::kPoses ||
         kind == Kind::kShape || kind == Kind::kArchitecture;
}

// The first half of a file; a text file of lines is cut halfway along its first line, since a cut
// at or near a line's end can leave a good shorter file (fewer lines, the last number shorter).
std::string Truncated(const std::string& good, bool lines) {
  if (!lines) return good.substr(0, good.size() / 2);
  return good.substr(0, good.find('\n') / 2);
}

std::vector<BadCase> BadCases(Kind kind, const std::filesystem::path& synth) {
  const std::string good = GoodFile(kind, synth);
  const std::string png = ReadFileText(synth / "depth_1_0000001.png");
  std::vector<BadCase> cases = {{"missing", ""},
                                {"empty", ""},
                                {"truncated", Truncated(good, kind == Kind::kJointsText || kind == Kind::kPoses)},
                                {"wrong kind", kind == Kind::kDepth ? CorpusFile("camera_file_fuzzer/camera.json") : png}};
  if (IsText(kind)) {
    cases.push_back({"NaN", FirstNumberReplaced(good, "nan")});
    cases.push_back({"infinity", FirstNumberReplaced(good, "inf")});
    cases.push_back({"overflow (1e400)", FirstNumberReplaced(good, "1e400")});
  }
  if (kind == Kind::kDepth) {
    cases.push_back({"depth 320x240", PngBytes(cv::Mat(240, 320, CV_16UC1, cv::Scalar(700)))});
    cases.push_back({"depth 8-bit", PngBytes(cv::Mat(480, 640, CV_8UC1, cv::Scalar(70)))});
    cases.push_back({"colour PNG", ReadFileText(synth / "rgb_1_0000001.png")});
  }
  if (kind == Kind::kCamera) {
    const std::regex fx("\"fx\": [0-9.]+");
    cases.push_back({"focal length 0", std::regex_replace(good, fx, "\"fx\": 0.0")});
    cases.push_back({"focal length -588", std::regex_replace(good, fx, "\"fx\": -588.0")});
  }
  return cases;
}

std::string Replaced(std::string text, const std::vector<std::pair<std::string, std::string>>& names) {
  for (const auto& [name, value] : names) {
    for (std::size_t at = text.find(name); at != std::string::npos; at = text.find(name)) text.replace(at, name.size(), value);
  }
  return text;
}

std::vector<std::string> MessageLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.find("% ") == std::string::npos && line.find("%)") == std::string::npos) lines.push_back(line);
  }
  return lines;
}

// The synthetic dataset every case reads its good files from, made once.
const std::filesystem::path& Synth() {
  static const testing::TempDir dir;
  static const std::filesystem::path synth = [] {
    const std::filesystem::path out = dir / "s";
    const auto result = RunTool("synth", "--out " + out.string() + " --frames 2 --cameras 3 --color --seed 1");
    EXPECT_EQ(result.exit_code, 0) << result.stderr_text;
    return out;
  }();
  return synth;
}

class BadInputTool : public ::testing::TestWithParam<std::size_t> {};

TEST_P(BadInputTool, EveryBadFileIsOneLineNamingItAndNothingIsWritten) {
  const Input& input = Inputs()[GetParam()];
  const std::filesystem::path& synth = Synth();
  ASSERT_TRUE(std::filesystem::exists(synth / "depth_1_0000001.png"));
  const std::string tool = input.tool.substr(0, input.tool.find(' '));
  const std::string subcommand = input.tool.size() > tool.size() ? input.tool.substr(tool.size() + 1) + " " : "";
  std::ostringstream table;
  for (const BadCase& bad : BadCases(input.kind, synth)) {
    SCOPED_TRACE(input.tool + " " + input.arguments + ": " + bad.name);
    testing::TempDir dir;
    std::filesystem::path file = dir / "input" / FileName(input.kind);
    std::filesystem::path data = synth;
    if (input.arguments.find("{D}") != std::string::npos) {
      data = dir / "data";
      std::filesystem::copy(synth, data);
      file = data / "depth_1_0000001.png";
      std::filesystem::remove(file);
    }
    std::filesystem::create_directories(dir / "input");
    std::filesystem::create_directories(dir / "scratch");
    if (bad.name != "missing") testing::WriteBytes(file, bad.bytes);
    const std::string arguments = Replaced(input.arguments, {{"{F}", file.string()},
                                                             {"{S}", synth.string()},
                                                             {"{D}", data.string()},
                                                             {"{T}", (dir / "scratch").string()}});
    const auto result = RunTool(tool, subcommand + arguments);
    EXPECT_EQ(result.exit_code, 1) << result.stdout_text << result.stderr_text;
    const std::vector<std::string> lines = MessageLines(result.stderr_text);
    std::string message;
    int errors = 0;
    for (const std::string& line : lines) {
      if (line.rfind(tool + ": error: ", 0) == 0) {
        ++errors;
        message = line;
      }
      EXPECT_EQ(line.find("terminate"), std::string::npos) << line;
      EXPECT_EQ(line.find("Sanitizer"), std::string::npos) << line;
    }
    EXPECT_EQ(errors, 1) << result.stderr_text;
    // The bad file is named (a dataset's bad frame may be named by its folder and frame).
    const bool named = message.find(file.string()) != std::string::npos ||
                       message.find(file.filename().string()) != std::string::npos;
    EXPECT_TRUE(named) << message;
    EXPECT_TRUE(std::filesystem::is_empty(dir / "scratch")) << "a failed run wrote into " << (dir / "scratch");
    table << "| `" << input.tool << " " << InputFlag(input.arguments) << "` | " << bad.name << " | "
          << Replaced(message, {{file.string(), "FILE"}, {synth.string(), "DATA"}, {(dir / "scratch").string(), "OUT"}, {tool + ": error: ", ""}})
          << " |\n";
  }
  if (const char* path = std::getenv("HANDPOSE_BAD_INPUT_TABLE")) {
    std::ofstream(path, std::ios::app) << table.str();
  }
}

INSTANTIATE_TEST_SUITE_P(EveryTool, BadInputTool, ::testing::Range<std::size_t>(0, Inputs().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& info) {
                           std::string name;
                           for (char c : Inputs()[info.param].tool + "_" + std::to_string(info.param + 1)) {
                             name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace handpose
