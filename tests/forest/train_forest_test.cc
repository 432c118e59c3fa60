#include "handpose/forest/train_forest.h"

#include <fstream>

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/forest/forest_shards.h"
#include "handpose/forest/learning_curve.h"
#include "testing/error_of.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

// A toy scene: a wall at 1500 mm, a "hand" disc at 600-700 mm and a "body" block at 1100 mm.
std::vector<ForestTrainingImage> ToyImages(int count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<ForestTrainingImage> images;
  for (int i = 0; i < count; ++i) {
    ForestTrainingImage image{cv::Mat(60, 80, CV_16UC1, cv::Scalar(1500)), cv::Mat(60, 80, CV_8UC1, cv::Scalar(0))};
    const int body_x = static_cast<int>(rng.Uniform(10, 70)), body_y = static_cast<int>(rng.Uniform(10, 50));
    const cv::Point body(body_x, body_y);
    cv::rectangle(image.depth, cv::Rect(body.x - 10, body.y - 20, 20, 40), cv::Scalar(1100), cv::FILLED);
    const int x = static_cast<int>(rng.Uniform(15, 65)), y = static_cast<int>(rng.Uniform(15, 45));
    const cv::Point centre(x, y);
    const int radius = static_cast<int>(rng.Uniform(5, 9));
    cv::circle(image.depth, centre, radius, cv::Scalar(rng.Uniform(600, 700)), cv::FILLED);
    cv::circle(image.mask, centre, radius, cv::Scalar(255), cv::FILLED);
    image.depth.rowRange(0, 3).setTo(0);  // a band of missing depth
    images.push_back(image);
  }
  return images;
}

ForestTrainingOptions SmallOptions() {
  ForestTrainingOptions options;
  options.trees = 3;  // odd, so that no pixel is a tie
  options.max_height = 10;
  options.candidates = 2000;  // 40 offset pairs x 49 thresholds
  options.pixels_per_class = 60;
  options.features.min_offset = 500;
  options.features.max_offset = 20000;
  return options;
}

double ErrorRatio(const DecisionForest& forest, const std::vector<ForestTrainingImage>& images) {
  double wrong = 0, hand = 0;
  for (const ForestTrainingImage& image : images) {
    const cv::Mat probability = forest.HandProbability(image.depth);
    const cv::Mat predicted = (probability > 0.5) & (image.depth > 0);
    const cv::Mat truth = (image.mask > 0) & (image.depth > 0);
    wrong += cv::countNonZero(predicted != truth);
    hand += cv::countNonZero(truth);
  }
  return wrong / hand;
}

TEST(TrainForest, ATinyForestLearnsASeparableToyScene) {
  const DecisionForest forest = TrainDecisionForest(ToyImages(60, 1), SmallOptions());
  EXPECT_EQ(forest.trees().size(), 3u);
  EXPECT_LT(ErrorRatio(forest, ToyImages(10, 99)), 0.01) << "held-out toy images";
  ForestInferenceOptions strided_options;
  strided_options.stride = 2;
  const cv::Mat strided = forest.HandProbability(ToyImages(1, 5)[0].depth, strided_options);
  EXPECT_EQ(strided.size(), cv::Size(80, 60));
}

TEST(TrainForest, MoreBackgroundPixelsPerHandPixelAlsoLearnTheToyScene) {
  ForestTrainingOptions options = SmallOptions();
  options.background_per_hand = 4;
  const DecisionForest forest = TrainDecisionForest(ToyImages(60, 1), options);
  EXPECT_LT(ErrorRatio(forest, ToyImages(10, 99)), 0.01) << "held-out toy images";
  // The draw differs (more background pixels reach the nodes), and the setting is recorded.
  const DecisionForest balanced = TrainDecisionForest(ToyImages(60, 1), SmallOptions());
  EXPECT_NE(forest.trees()[0].nodes.size(), balanced.trees()[0].nodes.size());
  EXPECT_EQ(options.ToJson().at("background_per_hand"), 4.0);
}

TEST(LearningCurve, EveryTreeCountAtEveryHeightAndDeeperIsBetterOnTheToyScene) {
  const DecisionForest forest = TrainDecisionForest(ToyImages(60, 1), SmallOptions());
  const std::vector<LearningCurvePoint> curve = MeasureLearningCurve(forest, ToyImages(10, 99), {1, 3, 100});
  // Heights 1, 3 and the forest's own (100 is past it), for 1..3 trees.
  ASSERT_EQ(curve.size(), 9u);
  EXPECT_EQ(curve[0].trees, 1);
  EXPECT_EQ(curve[0].height, 1);
  EXPECT_EQ(curve[8].trees, 3);
  int height = 0;
  for (const DecisionTree& tree : forest.trees()) height = std::max(height, tree.Height());
  EXPECT_EQ(curve[8].height, height);
  EXPECT_LT(curve[8].error_ratio, curve[6].error_ratio) << "a whole forest beats one cut at height 1";
  testing::TempDir dir;
  WriteLearningCurveCsv(dir / "curve.csv", curve);
  WriteLearningCurvePlot(dir / "curve.png", curve);
  EXPECT_GT(std::filesystem::file_size(dir / "curve.png"), 1000u);
  std::ifstream csv(dir / "curve.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "trees,height,error_ratio,false_positive_share,false_negative_share");
}

// Toy images whose labels the depth explains only in part (random blocks of "hand"), so that a tree
// grows many nodes on several levels.
std::vector<ForestTrainingImage> PartlyRandomToyImages(int count, std::uint64_t seed) {
  std::vector<ForestTrainingImage> images = ToyImages(count, seed);
  Rng rng(seed + 100);
  for (ForestTrainingImage& image : images) {
    for (int block = 0; block < 30; ++block) {
      const int x = static_cast<int>(rng.Uniform(0, 72)), y = static_cast<int>(rng.Uniform(3, 52));
      const cv::Rect box(x, y, 8, 8);
      image.mask(box).setTo(rng.Uniform() < 0.5 ? 0 : 255);
    }
  }
  return images;
}

void ExpectSameTree(const DecisionTree& a, const DecisionTree& b) {
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t n = 0; n < a.nodes.size(); ++n) {
    EXPECT_EQ(a.nodes[n].feature.du1, b.nodes[n].feature.du1) << "node " << n;
    EXPECT_EQ(a.nodes[n].feature.dv2, b.nodes[n].feature.dv2) << "node " << n;
    EXPECT_EQ(a.nodes[n].feature.threshold, b.nodes[n].feature.threshold) << "node " << n;
    EXPECT_EQ(a.nodes[n].left, b.nodes[n].left) << "node " << n;
    EXPECT_EQ(a.nodes[n].hand_probability, b.nodes[n].hand_probability) << "node " << n;
  }
}

TEST(TrainForest, ChunksOfImagesAndPassesOverThemDoNotChangeTheTree) {
  const auto images = PartlyRandomToyImages(9, 5);
  const ForestTrainingOptions options = SmallOptions();
  const DecisionTree reference = TrainDecisionTree(images, options, 0);
  ASSERT_GT(reference.nodes.size(), 20u) << "a tree with several levels of several nodes";
  ForestTrainingOptions chunked = options;
  chunked.images_per_chunk = 2;  // pass over two images at a time
  ExpectSameTree(reference, TrainDecisionTree(images, chunked, 0));
  chunked.images_per_chunk = 1;
  chunked.max_histogram_bytes = 1;  // one node a pass: a pass over the images for every node
  ExpectSameTree(reference, TrainDecisionTree(images, chunked, 0));
}

TEST(TrainForest, TreesAreLaidOutDepthFirstWithSiblingsSideBySide) {
  const auto images = PartlyRandomToyImages(9, 6);
  const DecisionTree tree = TrainDecisionTree(images, SmallOptions(), 0);
  ASSERT_GT(tree.nodes.size(), 20u);
  // Walking depth first, left first, and giving each split's children the next two places
  // reproduces the numbering exactly.
  std::size_t next = 1;
  std::vector<std::size_t> stack = {0};
  while (!stack.empty()) {
    const ForestNode& node = tree.nodes[stack.back()];
    stack.pop_back();
    if (node.is_leaf()) continue;
    EXPECT_EQ(node.left, static_cast<std::int32_t>(next));
    EXPECT_EQ(node.right, static_cast<std::int32_t>(next + 1));
    next += 2;
    stack.push_back(static_cast<std::size_t>(node.right));
    stack.push_back(static_cast<std::size_t>(node.left));
  }
  EXPECT_EQ(next, tree.nodes.size()) << "every node reached once";
}

TEST(TrainForest, TheSameForestForOneAndTwoThreads) {
  ForestTrainingOptions options = SmallOptions();
  options.parallel.num_threads = 1;
  const DecisionTree one = TrainDecisionTree(ToyImages(8, 2), options, 1);
  options.parallel.num_threads = 2;
  const DecisionTree two = TrainDecisionTree(ToyImages(8, 2), options, 1);
  ASSERT_EQ(one.nodes.size(), two.nodes.size());
  for (std::size_t n = 0; n < one.nodes.size(); ++n) {
    EXPECT_EQ(one.nodes[n].feature.du1, two.nodes[n].feature.du1);
    EXPECT_EQ(one.nodes[n].feature.threshold, two.nodes[n].feature.threshold);
    EXPECT_EQ(one.nodes[n].hand_probability, two.nodes[n].hand_probability);
  }
}

TEST(ForestFile, RoundTripAndDamagedFiles) {
  testing::TempDir dir;
  const DecisionForest forest = TrainDecisionForest(ToyImages(6, 3), SmallOptions());
  WriteForestFile(dir / "forest.bin", forest, SmallOptions().ToJson());
  nlohmann::json settings;
  const DecisionForest read = ReadForestFile(dir / "forest.bin", &settings);
  EXPECT_EQ(settings["candidates"], 2000);
  EXPECT_EQ(settings["trees"], 3);
  const cv::Mat depth = ToyImages(1, 8)[0].depth;
  EXPECT_EQ(cv::norm(forest.HandProbability(depth), read.HandProbability(depth), cv::NORM_INF), 0.0);
  const std::size_t size = std::filesystem::file_size(dir / "forest.bin");
  for (std::size_t cut : {std::size_t{5}, size / 2, size - 1}) {
    testing::WriteTruncatedCopy(dir / "forest.bin", dir / "cut.bin", cut);
    EXPECT_THROW(ReadForestFile(dir / "cut.bin"), Error) << cut;
  }
  EXPECT_THROW(ReadForestFile(dir / "missing.bin"), Error);
}

TEST(TrainForest, AResumedTrainingGivesTheSameForest) {
  testing::TempDir dir;
  const auto images = ToyImages(8, 4);
  ForestTrainingOptions options = SmallOptions();
  options.trees = 3;
  const DecisionForest straight = TrainDecisionForest(images, options);
  // An interrupted run: a checkpoint holding only the first tree.
  WriteForestFile(dir / "checkpoint.bin", DecisionForest({straight.trees()[0]}), options.ToJson());
  const DecisionForest resumed = TrainDecisionForest(images, options, dir / "checkpoint.bin");
  ASSERT_EQ(resumed.trees().size(), 3u);
  const cv::Mat depth = ToyImages(1, 6)[0].depth;
  EXPECT_EQ(cv::norm(straight.HandProbability(depth), resumed.HandProbability(depth), cv::NORM_INF), 0.0);
  EXPECT_EQ(ReadForestFile(dir / "checkpoint.bin").trees().size(), 3u) << "the checkpoint holds every tree at the end";
  // A checkpoint of other settings is refused rather than mixed in.
  ForestTrainingOptions other = options;
  other.candidates = 50;
  EXPECT_THROW(TrainDecisionForest(images, other, dir / "checkpoint.bin"), Error);
}

TEST(TrainForest, AFinishedForestGrowsByMoreTreesAsIfTrainedWithThemAtOnce) {
  testing::TempDir dir;
  const auto images = ToyImages(8, 4);
  ForestTrainingOptions options = SmallOptions();
  options.trees = 1;
  TrainDecisionForest(images, options, dir / "forest.bin");
  options.trees = 3;
  const DecisionForest grown = TrainDecisionForest(images, options, dir / "forest.bin");
  const DecisionForest at_once = TrainDecisionForest(images, options);
  ASSERT_EQ(grown.trees().size(), 3u);
  const cv::Mat depth = ToyImages(1, 6)[0].depth;
  EXPECT_EQ(cv::norm(grown.HandProbability(depth), at_once.HandProbability(depth), cv::NORM_INF), 0.0);
}

TEST(ForestShards, ShardsJoinIntoTheFileOfOneRunAndTheMergeNamesWhatIsMissing) {
  testing::TempDir dir;
  const auto images = ToyImages(8, 4);
  ForestTrainingOptions options = SmallOptions();
  options.trees = 5;
  TrainDecisionForest(images, options, dir / "one.bin");
  const std::filesystem::path forest = dir / "forest.bin";
  EXPECT_EQ(ForestShardPath(forest, {2, 3}).filename(), "forest.bin.shard-2-of-3");
  EXPECT_EQ(ForestShardTrees(5, {1, 3}).end, 1);
  EXPECT_EQ(ForestShardTrees(5, {2, 3}).first, 1);
  EXPECT_EQ(ForestShardTrees(5, {3, 3}).end, 5);
  EXPECT_EQ(TrainForestShard(images, options, {3, 3}, forest).trees().size(), 2u);
  const auto merge_error = [&](const ForestTrainingOptions& merge_options) {
    return testing::ErrorOf([&] { MergeForestShards(forest, merge_options, 3); });
  };
  EXPECT_NE(merge_error(options).find("shard 1/3 is missing"), std::string::npos);
  EXPECT_NE(merge_error(options).find("shard 2/3 is missing"), std::string::npos);
  TrainForestShard(images, options, {1, 3}, forest);
  // Shard 2 interrupted after its first tree: the merge says so, and a rerun finishes it.
  const DecisionForest shard2 = TrainForestShard(images, options, {2, 3}, forest);
  WriteForestFile(ForestShardPath(forest, {2, 3}), DecisionForest({shard2.trees()[0]}), ForestShardSettings(options, {2, 3}, images.size()));
  EXPECT_NE(merge_error(options).find("shard 2/3 is not finished (" + ForestShardPath(forest, {2, 3}).string() + " holds 1 of its 2 trees)"),
            std::string::npos) << merge_error(options);
  TrainForestShard(images, options, {2, 3}, forest);
  WriteForestFile(forest, MergeForestShards(forest, options, 3).forest, options.ToJson());
  EXPECT_EQ(ReadFileText(forest), ReadFileText(dir / "one.bin"));
  EXPECT_EQ(MergeForestShards(forest, options, 3).training_images, images.size());
  // Other settings than the shards': a merge refuses to mix them.
  ForestTrainingOptions other = options;
  other.candidates = 50;
  EXPECT_NE(merge_error(other).find("shard 1/3 was trained with other settings"), std::string::npos);
  // Shards of a training on other images.
  const auto fewer = ToyImages(7, 4);
  std::filesystem::remove(ForestShardPath(forest, {1, 3}));
  TrainForestShard(fewer, options, {1, 3}, forest);
  EXPECT_NE(merge_error(options).find("shard 2/3 was trained on 8 images, shard 1/3 on 7"), std::string::npos)
      << merge_error(options);
  EXPECT_THROW(ForestShardTrees(2, {1, 3}), Error);
  EXPECT_THROW(ForestShardTrees(5, {4, 3}), Error);
}

TEST(TrainForest, RejectsBadInput) {
  EXPECT_THROW(TrainDecisionTree({}, SmallOptions(), 0), Error);
  std::vector<ForestTrainingImage> wrong = {{cv::Mat(4, 4, CV_32FC1), cv::Mat(4, 4, CV_8UC1)}};
  EXPECT_THROW(TrainDecisionTree(wrong, SmallOptions(), 0), Error);
  std::vector<ForestTrainingImage> empty = {{cv::Mat(4, 4, CV_16UC1, cv::Scalar(0)), cv::Mat(4, 4, CV_8UC1, cv::Scalar(0))}};
  EXPECT_THROW(TrainDecisionTree(empty, SmallOptions(), 0), Error);
  ForestTrainingOptions options = SmallOptions();
  options.trees = 0;
  EXPECT_THROW(options.Check(), Error);
  options = SmallOptions();
  options.background_per_hand = 0;
  EXPECT_THROW(options.Check(), Error);
}

}  // namespace
}  // namespace handpose
