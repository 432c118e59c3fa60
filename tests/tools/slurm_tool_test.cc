// The long jobs as Slurm array jobs on a real one-node cluster (scripts/slurm/local-cluster.sh, as
// root; scripts/slurm/submit.sh submits): each job's shards and merge give the files one process
// writes, a task killed mid-way and requeued finishes the job alike, and a failed shard stops the
// merge, which names it. Where the cluster cannot start (not root, no Slurm), every test skips with
// the start script's one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <sstream>
#include <thread>

#include "handpose/core/dataset_layout.h"
#include "handpose/core/file_io.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"
#include "tools/long_jobs.h"
#include "tools/run_command.h"

namespace handpose::testing {
namespace {

// How long a test waits for its jobs before it cancels them and fails.
constexpr std::chrono::seconds kJobTimeout(300);

std::string Quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

std::string Joined(const std::vector<std::string>& words) {
  std::string text;
  for (const std::string& word : words) text += (text.empty() ? "" : " ") + Quoted(word);
  return text;
}

// The cluster of this test process: started before its test, stopped after it.
class SlurmTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::filesystem::path dir = BinaryDir() / "slurm-cluster";
    const CommandResult start = RunShell("bash " + Quoted(SourceDir() / "scripts/slurm/local-cluster.sh") + " start " + Quoted(dir));
    if (start.exit_code == 2) {
      skip_reason_ = new std::string(start.stderr_text);
      return;
    }
    ASSERT_EQ(start.exit_code, 0) << start.stdout_text << start.stderr_text;
    setenv("SLURM_CONF", (dir / "slurm.conf").c_str(), 1);
    setenv("HANDPOSE_TOOLS", HANDPOSE_TOOL_DIR, 1);
  }
  static void TearDownTestSuite() {
    if (skip_reason_ == nullptr) {
      RunShell("bash " + Quoted(SourceDir() / "scripts/slurm/local-cluster.sh") + " stop " + Quoted(BinaryDir() / "slurm-cluster"));
    }
  }
  void SetUp() override {
    if (skip_reason_ != nullptr) GTEST_SKIP() << *skip_reason_;
  }

  // Submits tool's array job of `shards` shards with its merge, from the test's folder: the array's
  // job id and the merge's ("" with --no-merge).
  std::pair<std::string, std::string> Submit(const std::string& tool, int shards, const std::string& options,
                                             const std::vector<std::string>& arguments) {
    const CommandResult submitted =
        RunShell("cd " + Quoted(dir_.path()) + " && bash " + Quoted(SourceDir() / "scripts/slurm/submit.sh") + " " + tool +
                 " --shards " + std::to_string(shards) + " --cpus-per-task 1 --mem 1G --time 10:00 --logs " +
                 Quoted(dir_ / "logs") + " --parsable " + options + " -- " + Joined(arguments));
    EXPECT_EQ(submitted.exit_code, 0) << submitted.stderr_text;
    std::istringstream ids(submitted.stdout_text);
    std::pair<std::string, std::string> jobs;
    ids >> jobs.first >> jobs.second;
    return jobs;
  }

  // Waits until none of the jobs is queued or running. On the time-out, or when what is left waits
  // on a dependency that can no longer be met (a task failed), they are cancelled.
  static bool WaitForJobs(const std::string& jobs) {
    const auto deadline = std::chrono::steady_clock::now() + kJobTimeout;
    while (std::chrono::steady_clock::now() < deadline) {
      const CommandResult queued = RunShell("squeue -h -j " + jobs + " -o %r");
      if (queued.exit_code == 0 && queued.stdout_text.empty()) return true;
      if (queued.stdout_text == "DependencyNeverSatisfied\n") break;
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    RunShell("scancel " + jobs);
    return false;
  }

  // A job's field as `scontrol show job` prints it ("JobState", "Reason"), or "" when unknown.
  static std::string JobField(const std::string& job, const std::string& field) {
    const CommandResult shown = RunShell("scontrol -o show job " + job);
    const std::size_t at = shown.stdout_text.find(" " + field + "=");
    if (at == std::string::npos) return "";
    const std::size_t begin = at + field.size() + 2;
    return shown.stdout_text.substr(begin, shown.stdout_text.find_first_of(" \n", begin) - begin);
  }

  std::string Log(const std::string& name) const { return ReadFileText(dir_ / "logs" / name); }

  TempDir dir_;
  static std::string* skip_reason_;
};

std::string* SlurmTest::skip_reason_ = nullptr;

// fit-dataset's small job on a 3-camera sequence of 3 users (3 sequences, 3 frames each).
std::vector<std::string> FitArguments(const std::filesystem::path& data, const std::filesystem::path& out) {
  return {"--data", data.string(), "--cameras", "1,2,3", "--init", (data / "coefficients.txt").string(), "--dataset-masks",
          "--generations", "10", "--global-generations", "4", "--simplex-evaluations", "150", "--calibration-candidates", "2",
          "--calibration-frames", "2", "--calibration-rounds", "1", "--calibration-evaluations", "12", "--out",
          (out / "fit").string(), "--report", (out / "report.json").string()};
}

void MakeFitSequence(const std::filesystem::path& data) {
  const CommandResult made = RunTool("synth", "--out " + Quoted(data) + " --frames 9 --cameras 3 --users 3 --sequence --seed 1");
  ASSERT_EQ(made.exit_code, 0) << made.stderr_text;
}

// The shards' own reports (REPORT.shard-k-of-3) beside the merge's, which are checked to be there
// and removed: the rest is compared with one process's outputs.
void RemoveShardReports(const std::filesystem::path& out) {
  for (int k = 1; k <= 3; ++k) {
    const std::filesystem::path report = out / ("report.json.shard-" + std::to_string(k) + "-of-3");
    EXPECT_TRUE(std::filesystem::exists(report)) << report;
    std::filesystem::remove(report);
  }
}

// One process's outputs of a job.
void RunOneProcess(const std::string& tool, const std::vector<std::string>& arguments) {
  const CommandResult reference = RunTool(tool, Joined(arguments));
  ASSERT_EQ(reference.exit_code, 0) << reference.stderr_text;
}

// submit.sh's bad options: one line each, before anything is submitted (no cluster needed).
TEST(SubmitScript, BadOptionsAreOneLineAndSubmitNothing) {
  const std::string submit = "bash " + Quoted(SourceDir() / "scripts/slurm/submit.sh");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"track --shards 2 -- --out x", "TOOL must be synth, train-forest or fit-dataset, not \"track\""},
      {"synth --shards 0 -- --out x", "--shards must be a whole number >= 1, not \"0\""},
      {"synth -- --out x", "--shards must be a whole number >= 1, not \"\""},
      {"synth --shards 2 --cpus-per-task two -- --out x", "--cpus-per-task must be a whole number >= 1"},
      {"synth --shards 2 --tasks 'a;b' -- --out x", "--tasks must be a list such as 3 or 2,5-7"},
      {"synth --shards 2 --frames 10", "unknown option \"--frames\" (the tool's arguments come after --)"},
      {"synth --shards 2 -- --out x --shard 1/2", "the tool's arguments may not hold --shard: submit.sh adds it"},
      {"fit-dataset --shards 2 -- --merge-shards=2", "may not hold --merge-shards=2"}};
  for (const auto& [arguments, message] : cases) {
    const CommandResult refused = RunShell(submit + " " + arguments);
    EXPECT_EQ(refused.exit_code, 2) << arguments;
    EXPECT_NE(refused.stderr_text.find(message), std::string::npos) << arguments << ": " << refused.stderr_text;
    EXPECT_EQ(std::count(refused.stderr_text.begin(), refused.stderr_text.end(), '\n'), 1) << refused.stderr_text;
    EXPECT_TRUE(refused.stdout_text.empty()) << refused.stdout_text;
  }
}

// submit.sh --dry-run: the two sbatch command lines it would run (no cluster needed).
TEST(SubmitScript, ADryRunPrintsTheArrayAndTheMergeItWouldSubmit) {
  TempDir dir;
  const CommandResult dry = RunShell("cd " + Quoted(dir.path()) + " && HANDPOSE_TOOLS=" + Quoted(HANDPOSE_TOOL_DIR) + " bash " +
                                     Quoted(SourceDir() / "scripts/slurm/submit.sh") +
                                     " fit-dataset --shards 8 --max-running 4 --gpus 1 --partition gpu --logs logs "
                                     "--sbatch-option=--account=lab --dry-run -- --data 'my capture' --out labels");
  ASSERT_EQ(dry.exit_code, 0) << dry.stderr_text;
  std::istringstream lines(dry.stdout_text);
  std::string array, merge, extra;
  std::getline(lines, array);
  std::getline(lines, merge);
  EXPECT_FALSE(std::getline(lines, extra)) << dry.stdout_text;
  for (const char* part : {"'--array=1-8%4'", "'--gres=gpu:1'", "'--partition=gpu'", "'--account=lab'",
                                  "'--cpus-per-task=2'", "shard.sbatch' 'fit-dataset' '8' '--data' 'my capture' '--out' 'labels'"}) {
    EXPECT_NE(array.find(part), std::string::npos) << part << " not in " << array;
  }
  for (const char* part : {"'--dependency=afterok:ARRAY_JOB'", "merge.sbatch' 'fit-dataset' '8' '--data' 'my capture'"}) {
    EXPECT_NE(merge.find(part), std::string::npos) << part << " not in " << merge;
  }
  EXPECT_EQ(merge.find("--array"), std::string::npos) << merge;
  EXPECT_FALSE(std::filesystem::exists(dir / "logs")) << "a dry run makes nothing";
}

TEST_F(SlurmTest, SynthShardsAndTheirMergeGiveTheFilesOfOneProcess) {
  RunOneProcess("synth", LongJobArguments("synth", {}, dir_ / "one"));
  const auto started = std::chrono::steady_clock::now();
  const auto [array, merge] = Submit("synth", 3, "", LongJobArguments("synth", {}, dir_ / "cluster"));
  ASSERT_TRUE(WaitForJobs(array + "," + merge));
  std::printf("synth: 3 shards and their merge in %.0f s on the cluster\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  EXPECT_EQ(JobField(merge, "JobState"), "COMPLETED") << Log("synth-merge-" + merge + ".out");
  ExpectSameOutputs("synth", dir_ / "one", dir_ / "cluster", "after the cluster's shards and merge");
}

TEST_F(SlurmTest, TrainForestShardsAndTheirMergeGiveTheForestOfOneProcess) {
  ASSERT_NO_FATAL_FAILURE(MakeLongJobInputs("train-forest", dir_ / "inputs"));
  for (const char* out : {"one", "cluster"}) std::filesystem::create_directories(dir_ / out);
  RunOneProcess("train-forest", LongJobArguments("train-forest", dir_ / "inputs", dir_ / "one"));
  const auto [array, merge] = Submit("train-forest", 3, "", LongJobArguments("train-forest", dir_ / "inputs", dir_ / "cluster"));
  ASSERT_TRUE(WaitForJobs(array + "," + merge));
  EXPECT_EQ(JobField(merge, "JobState"), "COMPLETED") << Log("train-forest-merge-" + merge + ".out");
  // The shards' files stay beside the forest (a merge can be run again); the rest is one process's.
  for (int k = 1; k <= 3; ++k) {
    const std::filesystem::path part = dir_ / "cluster" / ("forest.bin.shard-" + std::to_string(k) + "-of-3");
    EXPECT_TRUE(std::filesystem::exists(part)) << part;
    std::filesystem::remove(part);
  }
  ExpectSameOutputs("train-forest", dir_ / "one", dir_ / "cluster", "after the cluster's shards and merge");
}

TEST_F(SlurmTest, FitDatasetShardsAndTheirMergeGiveTheLabelsOfOneProcess) {
  ASSERT_NO_FATAL_FAILURE(MakeFitSequence(dir_ / "data"));
  RunOneProcess("fit-dataset", FitArguments(dir_ / "data", dir_ / "one"));
  const auto [array, merge] = Submit("fit-dataset", 3, "", FitArguments(dir_ / "data", dir_ / "cluster"));
  ASSERT_TRUE(WaitForJobs(array + "," + merge));
  EXPECT_EQ(JobField(merge, "JobState"), "COMPLETED") << Log("fit-dataset-merge-" + merge + ".out");
  RemoveShardReports(dir_ / "cluster");
  ExpectSameOutputs("fit-dataset", dir_ / "one", dir_ / "cluster", "after the cluster's shards and merge");
}

TEST_F(SlurmTest, ATaskKilledMidWayAndRequeuedFinishesTheJobAlike) {
  ASSERT_NO_FATAL_FAILURE(MakeFitSequence(dir_ / "data"));
  RunOneProcess("fit-dataset", FitArguments(dir_ / "data", dir_ / "one"));
  const auto [array, merge] = Submit("fit-dataset", 3, "", FitArguments(dir_ / "data", dir_ / "cluster"));
  // Shard 2 fits the second sequence (frames 4-6); its shape is written before its first frame, so
  // once the shape is there the task is mid-way.
  const std::filesystem::path shape = dir_ / "cluster" / "fit" / "fit" / "shape_0000004.json";
  const auto deadline = std::chrono::steady_clock::now() + kJobTimeout;
  while (!std::filesystem::exists(shape) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(std::filesystem::exists(shape));
  // Slurm ends the task (SIGTERM, then SIGKILL), as a preemption does, and queues it again.
  const CommandResult requeued = RunShell("scontrol requeue " + array + "_2");
  ASSERT_EQ(requeued.exit_code, 0) << requeued.stderr_text;
  // Slurm holds a requeued task for a while before it may start again; the test lets it go at once.
  while (JobField(array + "_2", "Reason") != "BeginTime" && JobField(array + "_2", "JobState") != "RUNNING" &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  RunShell("scontrol update jobid=" + array + "_2 StartTime=now");
  ASSERT_TRUE(WaitForJobs(array + "," + merge));
  EXPECT_EQ(JobField(merge, "JobState"), "COMPLETED") << Log("fit-dataset-merge-" + merge + ".out");
  const std::string task_log = Log("fit-dataset-" + array + "_2.out");
  // The rerun read the shape back instead of estimating it again.
  EXPECT_NE(task_log.find("restart 1"), std::string::npos) << task_log;
  EXPECT_NE(task_log.find("(0 shapes estimated"), std::string::npos) << task_log;
  RemoveShardReports(dir_ / "cluster");
  ExpectSameOutputs("fit-dataset", dir_ / "one", dir_ / "cluster", "after a task was killed and requeued");
}

TEST_F(SlurmTest, AFailedShardStopsTheMergeWhichNamesItAndARerunOfItFinishesTheJob) {
  ASSERT_NO_FATAL_FAILURE(MakeFitSequence(dir_ / "data"));
  RunOneProcess("fit-dataset", FitArguments(dir_ / "data", dir_ / "one"));
  // Frame 5 (shard 2's sequence) damaged: that task fails.
  const std::filesystem::path damaged = dir_ / "data" / DatasetFrameFileName(FrameKind::kDepth, 2, 5);
  std::filesystem::rename(damaged, dir_ / "kept.png");
  WriteTruncatedCopy(dir_ / "kept.png", damaged, 100);
  const std::vector<std::string> arguments = FitArguments(dir_ / "data", dir_ / "cluster");
  const CommandResult waited =
      RunShell("cd " + Quoted(dir_.path()) + " && bash " + Quoted(SourceDir() / "scripts/slurm/submit.sh") +
               " fit-dataset --shards 3 --cpus-per-task 1 --mem 1G --time 10:00 --logs " + Quoted(dir_ / "logs") + " --wait -- " +
               Joined(arguments));
  EXPECT_EQ(waited.exit_code, 1);
  EXPECT_NE(waited.stderr_text.find("will never run: a task of job"), std::string::npos) << waited.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "cluster" / "fit" / "coefficients.txt")) << "no partial dataset";
  // The merge, run anyway, refuses and names the shard.
  std::vector<std::string> merge_arguments = arguments;
  merge_arguments.insert(merge_arguments.end(), {"--merge-shards", "3"});
  const CommandResult merged = RunTool("fit-dataset", Joined(merge_arguments));
  EXPECT_EQ(merged.exit_code, 1);
  EXPECT_NE(merged.stderr_text.find("cannot be merged: shard 2/3 lacks 3 frames, the first 4"), std::string::npos)
      << merged.stderr_text;
  // The frame mended, the shard rerun alone, with a merge after it: the whole job's labels.
  std::filesystem::rename(dir_ / "kept.png", damaged);
  const auto [array, merge] = Submit("fit-dataset", 3, "--tasks 2", arguments);
  ASSERT_FALSE(merge.empty());
  ASSERT_TRUE(WaitForJobs(array + "," + merge));
  EXPECT_EQ(JobField(merge, "JobState"), "COMPLETED") << Log("fit-dataset-merge-" + merge + ".out");
  RemoveShardReports(dir_ / "cluster");
  ExpectSameOutputs("fit-dataset", dir_ / "one", dir_ / "cluster", "after a failed shard was rerun");
}

}  // namespace
}  // namespace handpose::testing
