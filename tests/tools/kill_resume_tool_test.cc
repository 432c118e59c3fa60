// The long-running tools killed with SIGKILL at random moments and run again with the same arguments
// (scripts/kill-resume.sh does the same with larger jobs and 20 kills a tool). After every kill each
// output with a final name (not a temporary of WriteFileAtomically) must be whole, read by the
// library's own reader; after every rerun the outputs must be byte-identical to those of an
// uninterrupted run, but for the fields that are one run's timings or counts (Normalised).
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "handpose/convnet/convnet_model_file.h"
#include "handpose/core/binary_file.h"
#include "handpose/core/file_io.h"
#include "handpose/core/nyu_mat_files.h"
#include "handpose/core/png_io.h"
#include "handpose/core/random.h"
#include "handpose/forest/decision_forest.h"
#include "handpose/model/pose_file.h"
#include "testing/temp_dir.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

using testing::RunTool;
using testing::StartTool;
using testing::WaitForTool;

constexpr int kKills = 3;

// WriteFileAtomically's temporaries (.NAME.tmp.PID.ID) and train-forest's training cache.
bool IsTemporary(const std::string& name) {
  return (name.rfind('.', 0) == 0 && name.find(".tmp.") != std::string::npos) ||
         name.rfind("handpose-forest-cache-", 0) == 0;
}

// The files with final names under folder, relative to it, in order.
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

// Why an output is not whole ("" when it is): every kind is read as the tools read it.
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

void ExpectSameOutputs(const std::string& tool, const std::filesystem::path& reference, const std::filesystem::path& run,
                       const std::string& context) {
  const std::vector<std::string> names = FinalFiles(reference);
  ASSERT_EQ(FinalFiles(run), names) << context;
  for (const std::string& name : names) {
    EXPECT_EQ(Normalised(tool, name, ReadFileText(run / name)), Normalised(tool, name, ReadFileText(reference / name)))
        << name << " differs from the uninterrupted run's, " << context;
  }
}

// Runs tool (writing everything into out) to the end, then kKills times from an empty out: killed at
// a moment drawn uniformly in [0, the uninterrupted run's time), checked, and run again to the end.
void ExpectResumesAfterKills(const std::string& tool, const std::vector<std::string>& arguments,
                             const std::filesystem::path& out, std::uint64_t seed) {
  const std::filesystem::path reference = out.string() + "-reference", log = out.string() + ".log";
  std::filesystem::create_directories(out);
  const auto began = std::chrono::steady_clock::now();
  ASSERT_EQ(WaitForTool(StartTool(tool, arguments, log)), 0) << ReadFileText(log);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  std::filesystem::rename(out, reference);  // every run writes at the same paths (outputs may name them)
  Rng rng(seed);
  int mid_run = 0;
  for (int k = 0; k < kKills; ++k) {
    std::filesystem::remove_all(out);
    std::filesystem::create_directories(out);
    const double moment = rng.Uniform(0, seconds);
    const std::string context = "after a kill at " + std::to_string(moment) + " s of " + std::to_string(seconds) + " s";
    const pid_t pid = StartTool(tool, arguments, log);
    std::this_thread::sleep_for(std::chrono::duration<double>(moment));
    kill(pid, SIGKILL);
    const int status = WaitForTool(pid);
    ASSERT_TRUE(status == -SIGKILL || status == 0) << status << " " << context << "\n" << ReadFileText(log);
    mid_run += status == -SIGKILL ? 1 : 0;
    for (const std::string& name : FinalFiles(out)) {
      EXPECT_EQ(WholeFileProblem(out / name), "") << name << " is damaged " << context;
    }
    ASSERT_EQ(WaitForTool(StartTool(tool, arguments, log)), 0) << context << "\n" << ReadFileText(log);
    ExpectSameOutputs(tool, reference, out, context);
  }
  ::testing::Test::RecordProperty("kills_mid_run", mid_run);
}

// The inputs of the jobs: a 4-frame 2-camera sequence of 2 users and 2 held-out frames.
void MakeInputs(const testing::TempDir& dir) {
  const auto data = RunTool("synth", "--out " + (dir / "data").string() + " --frames 4 --cameras 2 --users 2 --sequence --seed 1");
  ASSERT_EQ(data.exit_code, 0) << data.stderr_text;
  const auto val = RunTool("synth", "--out " + (dir / "val").string() + " --frames 2 --seed 2");
  ASSERT_EQ(val.exit_code, 0) << val.stderr_text;
}

TEST(KillResumeTool, SynthResumesToTheSameDataset) {
  testing::TempDir dir;
  const std::filesystem::path out = dir / "out";
  ExpectResumesAfterKills("synth",
                          {"--out", (out / "data").string(), "--frames", "6", "--cameras", "2", "--users", "2", "--color",
                           "--seed", "5", "--report", (out / "report.json").string(), "--preview",
                           (out / "preview.png").string()},
                          out, 1);
}

TEST(KillResumeTool, TrainForestResumesToTheSameForest) {
  testing::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(MakeInputs(dir));
  const std::filesystem::path out = dir / "out";
  // A 1 MB budget pages the images from a cache file beside the forest.
  ExpectResumesAfterKills("train-forest",
                          {"--data", (dir / "data").string(), "--validation", (dir / "val").string(), "--out",
                           (out / "forest.bin").string(), "--trees", "5", "--height", "16", "--candidates", "3000",
                           "--pixels-per-image", "3000", "--memory-budget-mb", "1", "--report",
                           (out / "report.json").string(), "--curve", (out / "curve.csv").string(), "--curve-plot",
                           (out / "curve.png").string()},
                          out, 2);
}

TEST(KillResumeTool, FitDatasetResumesToTheSameFits) {
  testing::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(MakeInputs(dir));
  const std::filesystem::path out = dir / "out";
  ExpectResumesAfterKills("fit-dataset",
                          {"--data", (dir / "data").string(), "--cameras", "1,2", "--init",
                           (dir / "data" / "coefficients.txt").string(), "--dataset-masks", "--generations", "10", "--global-generations",
                           "4", "--simplex-evaluations", "150", "--follow-hand", "--out", (out / "fit").string(),
                           "--report", (out / "report.json").string()},
                          out, 3);
}

TEST(KillResumeTool, TrainConvNetResumesToTheSameNetwork) {
  testing::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(MakeInputs(dir));
  const std::filesystem::path out = dir / "out";
  ExpectResumesAfterKills("train-convnet",
                          {"--data", (dir / "data").string(), "--val", (dir / "val").string(), "--arch", "small",
                           "--epochs", "12", "--batch", "2", "--dropout", "0.2", "--lr-patience", "2",
                           "--save-every-epoch", "--out", (out / "convnet.bin").string(), "--report",
                           (out / "report.json").string(), "--curve", (out / "curve.csv").string(), "--curve-plot",
                           (out / "curve.png").string()},
                          out, 4);
}

}  // namespace
}  // namespace handpose
