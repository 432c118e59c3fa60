#include "handpose/forest/forest_training_set.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/png_io.h"
#include "handpose/core/random.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

// A synth-layout folder of `count` frames: a wall, a block for a body and a disc for the hand.
void WriteToyDataset(const std::filesystem::path& folder, int count) {
  std::filesystem::create_directories(folder);
  Rng rng(7);
  for (int frame = 1; frame <= count; ++frame) {
    cv::Mat depth(48, 64, CV_16UC1, cv::Scalar(1500)), mask(48, 64, CV_8UC1, cv::Scalar(0));
    cv::rectangle(depth, cv::Rect(static_cast<int>(rng.Uniform(0, 40)), 10, 16, 30), cv::Scalar(1100), cv::FILLED);
    const int x = static_cast<int>(rng.Uniform(12, 52)), y = static_cast<int>(rng.Uniform(12, 36));
    const cv::Point centre(x, y);
    cv::circle(depth, centre, 7, cv::Scalar(rng.Uniform(600, 700)), cv::FILLED);
    cv::circle(mask, centre, 7, cv::Scalar(255), cv::FILLED);
    depth.row(0).setTo(0);
    WriteDepthPng(folder / DatasetFrameFileName(FrameKind::kDepth, 1, frame), depth, DepthPngEncoding::kNyuPacked);
    WritePng(folder / DatasetFrameFileName(FrameKind::kMask, 1, frame), mask);
  }
}

ForestTrainingOptions SmallOptions() {
  ForestTrainingOptions options;
  options.trees = 2;
  options.max_height = 8;
  options.candidates = 980;  // 20 offset pairs x 49 thresholds
  options.pixels_per_class = 40;
  options.features.min_offset = 500;
  options.features.max_offset = 20000;
  return options;
}

TEST(ForestTrainingSet, APagedSetHoldsTheSameImagesLeavesNoFileAndTrainsTheSameForest) {
  testing::TempDir dir;
  WriteToyDataset(dir / "a", 5);
  WriteToyDataset(dir / "b", 4);
  std::filesystem::create_directories(dir / "cache");
  ForestTrainingSetOptions in_memory, paged;
  paged.memory_budget_bytes = 3 * 48 * 64 * 2;  // two frames' worth: the nine frames are paged
  paged.cache_directory = dir / "cache";
  const ForestTrainingSet loaded = ForestTrainingSet::Load({dir / "a", dir / "b"}, in_memory);
  const ForestTrainingSet mapped = ForestTrainingSet::Load({dir / "a", dir / "b"}, paged);
  EXPECT_FALSE(loaded.is_mapped());
  ASSERT_TRUE(mapped.is_mapped());
  EXPECT_EQ(mapped.raw_bytes(), 9 * 3 * 48 * 64);
  EXPECT_TRUE(std::filesystem::is_empty(dir / "cache")) << "the cache file is unlinked once mapped";
  ASSERT_EQ(loaded.images().size(), 9u);
  ASSERT_EQ(mapped.images().size(), 9u);
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(cv::norm(loaded.images()[i].depth, mapped.images()[i].depth, cv::NORM_INF), 0) << i;
    EXPECT_EQ(cv::norm(loaded.images()[i].mask, mapped.images()[i].mask, cv::NORM_INF), 0) << i;
  }
  // The budget limits how many images a pass reads and the histograms' memory; the forest is the same.
  const ForestTrainingOptions fitted = mapped.FitToMemoryBudget(SmallOptions());
  EXPECT_EQ(fitted.images_per_chunk, 1u);
  EXPECT_LT(fitted.max_histogram_bytes, SmallOptions().max_histogram_bytes);
  EXPECT_EQ(loaded.FitToMemoryBudget(SmallOptions()).images_per_chunk, 0u) << "in memory: no limit";
  const DecisionForest from_memory = TrainDecisionForest(loaded.images(), SmallOptions());
  const DecisionForest from_pages = TrainDecisionForest(mapped.images(), fitted);
  for (const ForestTrainingImage& image : loaded.images()) {
    EXPECT_EQ(cv::norm(from_memory.HandProbability(image.depth), from_pages.HandProbability(image.depth), cv::NORM_INF), 0);
  }
  // A negative budget always pages, with half the physical memory to work in (not one frame a pass).
  ForestTrainingSetOptions always = paged;
  always.memory_budget_bytes = -1;
  const ForestTrainingSet always_paged = ForestTrainingSet::Load({dir / "a"}, always);
  EXPECT_TRUE(always_paged.is_mapped());
  EXPECT_GT(always_paged.memory_budget_bytes(), std::int64_t{1} << 20);
  EXPECT_GT(always_paged.FitToMemoryBudget(SmallOptions()).images_per_chunk, 5u);
  // Moved, the images stay valid; the mapping goes with them.
  ForestTrainingSet moved = ForestTrainingSet::Load({dir / "a"}, paged);
  const cv::Mat first = moved.images()[0].depth.clone();
  ForestTrainingSet target = std::move(moved);
  EXPECT_EQ(cv::norm(first, target.images()[0].depth, cv::NORM_INF), 0);
  EXPECT_TRUE(moved.images().empty());
}

// The cache file has no name while the frames are written into it, so a training killed then
// (SIGKILL: no destructor runs) leaves nothing in the cache folder. The load is held in the middle by a
// frame that is a FIFO: it reads the FIFO once the first frame is in the cache.
TEST(ForestTrainingSet, ALoadKilledWhileItWritesTheCacheLeavesNoFile) {
  testing::TempDir dir;
  WriteToyDataset(dir / "a", 2);
  std::filesystem::create_directories(dir / "cache");
  const std::filesystem::path fifo = dir / "a" / DatasetFrameFileName(FrameKind::kDepth, 1, 2);
  std::filesystem::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  ForestTrainingSetOptions paged;
  paged.memory_budget_bytes = -1;
  paged.cache_directory = dir / "cache";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      ForestTrainingSet::Load({dir / "a"}, paged);
    } catch (...) {
    }
    _exit(0);
  }
  // A writer opens the FIFO only once the load has it open for reading.
  int writer = -1;
  for (int attempt = 0; attempt < 3000 && writer < 0; ++attempt) {
    writer = open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (writer < 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_GE(writer, 0) << "the load never reached the second frame";
  EXPECT_TRUE(std::filesystem::is_empty(dir / "cache")) << "the cache file has a name while it is written";
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  if (writer >= 0) close(writer);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  EXPECT_TRUE(std::filesystem::is_empty(dir / "cache")) << "the killed load left its cache file";
}

TEST(ForestTrainingSet, BadFoldersAndFilesGiveErrorsNamingThem) {
  testing::TempDir dir;
  WriteToyDataset(dir / "a", 2);
  ForestTrainingSetOptions paged;
  paged.memory_budget_bytes = -1;
  paged.cache_directory = dir / "no-such-folder";
  try {
    ForestTrainingSet::Load({dir / "a"}, paged);
    ADD_FAILURE() << "a missing cache folder must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-folder"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ForestTrainingSet::Load({dir / "missing"}, {}), Error);
  EXPECT_THROW(ForestTrainingSet::Load({}, {}), Error);
  testing::WriteBytes(dir / "a" / DatasetFrameFileName(FrameKind::kDepth, 1, 2), "not a png");
  try {
    ForestTrainingSet::Load({dir / "a"}, {});
    ADD_FAILURE() << "a damaged frame must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("depth_1_0000002.png"), std::string::npos) << e.what();
  }
  ForestTrainingSetOptions bad;
  bad.depth_unit_mm = 0;
  EXPECT_THROW(bad.Check(), Error);
}

}  // namespace
}  // namespace handpose
