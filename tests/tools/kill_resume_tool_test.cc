// The long-running tools killed with SIGKILL at random moments and run again with the same arguments
// (scripts/kill-resume.sh does the same with larger jobs and 20 kills a tool). After every kill each
// output with a final name (not a temporary of WriteFileAtomically) must be whole, read by the
// library's own reader; after every rerun the outputs must be byte-identical to those of an
// uninterrupted run, but for the fields that are one run's timings or counts (long_jobs.h).
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "handpose/core/file_io.h"
#include "handpose/core/random.h"
#include "testing/temp_dir.h"
#include "tools/long_jobs.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

using testing::ExpectSameOutputs;
using testing::FinalFiles;
using testing::StartTool;
using testing::WaitForTool;

constexpr int kKills = 3;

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
      EXPECT_EQ(testing::WholeFileProblem(out / name), "") << name << " is damaged " << context;
    }
    ASSERT_EQ(WaitForTool(StartTool(tool, arguments, log)), 0) << context << "\n" << ReadFileText(log);
    ExpectSameOutputs(tool, reference, out, context);
    testing::ExpectNoTemporaries(out, context);  // the rerun removed what the killed writer left
  }
  ::testing::Test::RecordProperty("kills_mid_run", mid_run);
}

// Each long job, killed kKills times.
class KillResumeTool : public ::testing::TestWithParam<std::string> {};

TEST_P(KillResumeTool, ResumesToTheSameOutputs) {
  const std::string& tool = GetParam();
  testing::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(testing::MakeLongJobInputs(tool, dir.path()));
  const std::filesystem::path out = dir / "out";
  const std::size_t index = static_cast<std::size_t>(
      std::find(testing::LongJobTools().begin(), testing::LongJobTools().end(), tool) - testing::LongJobTools().begin());
  ExpectResumesAfterKills(tool, testing::LongJobArguments(tool, dir.path(), out), out, index + 1);
}

INSTANTIATE_TEST_SUITE_P(LongJobs, KillResumeTool, ::testing::ValuesIn(testing::LongJobTools()),
                         testing::LongJobTestName);

}  // namespace
}  // namespace handpose
