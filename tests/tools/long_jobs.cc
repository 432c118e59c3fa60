#include "tools/long_jobs.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "handpose/convnet/convnet_model_file.h"
#include "handpose/core/binary_file.h"
#include "handpose/core/file_io.h"
#include "handpose/core/nyu_mat_files.h"
#include "handpose/core/png_io.h"
#include "handpose/forest/decision_forest.h"
#include "handpose/model/pose_file.h"
#include "tools/run_command.h"

namespace handpose::testing {
namespace {

// An output as compared: JSON without the fields that legitimately differ between an uninterrupted
// run and a resumed one (each said why), every other file as its bytes.
std::string Normalised(const std::string& tool, const std::string& name, const std::string& bytes) {
  if (std::filesystem::path(name).extension() != ".json") return bytes;
  nlohmann::json value = nlohmann::json::parse(bytes);
  if (tool == "synth" && name == "report.json") value.erase("frames_written");  // by this run
  if (tool == "fit-dataset" && name.rfind("fit/fit/frame_", 0) == 0) value.erase("seconds");  // the frame's fit time
  if (tool == "fit-dataset" && name == "fit/fit_report.json") {
    for (nlohmann::json& frame : value.at("per_frame")) frame.erase("seconds");
  }
  if (tool == "fit-dataset" && name == "report.json") {
    // The run report is of this run: its frames, their time, objective and restarts.
    value = {{"frames", value.at("frames")}, {"frames_done", value.at("frames_done")}, {"complete", value.at("complete")}};
  }
  if (tool == "train-convnet" && name == "report.json") {
    value.erase("seconds");  // this run's time
    value.erase("resumed");  // whether this run found a checkpoint
    for (nlohmann::json& evaluation : value.at("validation")) evaluation.erase("mean_milliseconds");
  }
  return value.dump();
}

}  // namespace

const std::vector<std::string>& LongJobTools() {
  static const std::vector<std::string> tools = {"synth", "train-forest", "fit-dataset", "train-convnet"};
  return tools;
}

std::vector<std::string> LongJobArguments(const std::string& tool, const std::filesystem::path& inputs,
                                          const std::filesystem::path& out) {
  const std::string data = (inputs / "data").string(), val = (inputs / "val").string();
  if (tool == "synth") {
    return {"--out", (out / "data").string(), "--frames", "6", "--cameras", "2", "--users", "2", "--color", "--seed", "5",
            "--report", (out / "report.json").string(), "--preview", (out / "preview.png").string()};
  }
  if (tool == "train-forest") {
    // A 1 MB budget pages the images from a cache file beside the forest.
    return {"--data", data, "--validation", val, "--out", (out / "forest.bin").string(), "--trees", "5", "--height", "16",
            "--candidates", "3000", "--pixels-per-image", "3000", "--memory-budget-mb", "1", "--report",
            (out / "report.json").string(), "--curve", (out / "curve.csv").string(), "--curve-plot",
            (out / "curve.png").string()};
  }
  if (tool == "fit-dataset") {
    return {"--data", data, "--cameras", "1,2", "--init", (inputs / "data" / "coefficients.txt").string(), "--dataset-masks",
            "--generations", "10", "--global-generations", "4", "--simplex-evaluations", "150", "--follow-hand",
            "--calibration-candidates", "2", "--calibration-frames", "2", "--calibration-rounds", "1",
            "--calibration-evaluations", "12", "--out",
            (out / "fit").string(), "--report", (out / "report.json").string()};
  }
  if (tool == "train-convnet") {
    return {"--data", data, "--val", val, "--arch", "small", "--epochs", "12", "--batch", "2", "--dropout", "0.2",
            "--lr-patience", "2", "--save-every-epoch", "--out", (out / "convnet.bin").string(), "--report",
            (out / "report.json").string(), "--curve", (out / "curve.csv").string(), "--curve-plot",
            (out / "curve.png").string()};
  }
  ADD_FAILURE() << tool << " is not a long job";
  return {};
}

void MakeLongJobInputs(const std::string& tool, const std::filesystem::path& dir) {
  if (tool == "synth") return;
  const auto data = RunTool("synth", "--out " + (dir / "data").string() + " --frames 4 --cameras 2 --users 2 --sequence --seed 1");
  ASSERT_EQ(data.exit_code, 0) << data.stderr_text;
  const auto val = RunTool("synth", "--out " + (dir / "val").string() + " --frames 2 --seed 2");
  ASSERT_EQ(val.exit_code, 0) << val.stderr_text;
}

std::string LongJobTestName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name;
  for (char c : info.param) {
    if (c != '-') name += c;
  }
  return name;
}

void ExpectNoTemporaries(const std::filesystem::path& folder, const std::string& context) {
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    EXPECT_FALSE(IsTemporary(entry.path().filename().string())) << entry.path() << " left " << context;
  }
}

bool IsTemporary(const std::string& name) {
  return (name.rfind('.', 0) == 0 && name.find(".tmp.") != std::string::npos) ||
         name.rfind("handpose-forest-cache-", 0) == 0;
}

std::vector<std::string> FinalFiles(const std::filesystem::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file() && !IsTemporary(entry.path().filename().string())) {
      names.push_back(std::filesystem::relative(entry.path(), folder).string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string WholeFileProblem(const std::filesystem::path& path) {
  const std::string extension = path.extension().string();
  try {
    if (extension == ".png") {
      ReadPng(path);
    } else if (extension == ".json") {
      if (!nlohmann::json::accept(ReadFileText(path))) return "not valid JSON";
    } else if (extension == ".mat") {
      ReadNyuJointData(path);
    } else if (extension == ".txt") {
      ReadPoseFile(path);
    } else if (extension == ".csv") {
      const std::string text = ReadFileText(path);
      if (text.empty() || text.back() != '\n') return "no final newline";
    } else if (extension == ".bin" && ReadFileText(path).rfind("handpose forest ", 0) == 0) {
      ReadForestFile(path);
    } else if (extension == ".bin") {
      ReadConvNetFile(path);
    } else if (extension == ".ckpt") {
      ReadVersionedFile(path, "convnet_checkpoint", 2);
    } else {
      return "no check for this kind of file";
    }
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

void ExpectSameOutputs(const std::string& tool, const std::filesystem::path& reference, const std::filesystem::path& run,
                       const std::string& context) {
  const std::vector<std::string> names = FinalFiles(reference);
  ASSERT_EQ(FinalFiles(run), names) << context;
  for (const std::string& name : names) {
    EXPECT_EQ(Normalised(tool, name, ReadFileText(run / name)), Normalised(tool, name, ReadFileText(reference / name)))
        << name << " differs from the uninterrupted run's, " << context;
  }
}

}  // namespace handpose::testing
