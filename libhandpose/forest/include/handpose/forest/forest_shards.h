// A forest trained in shards, e.g. as the tasks of a cluster's array job (docs/cluster.md): the
// trees are independent given their seeds (every draw of tree t comes from a stream of (seed, t),
// train_forest.h), so shard k of n trains a contiguous block of them into a file of its own beside
// the forest, and the merge joins the blocks, in order, into the forest file one process writes,
// byte for byte. A shard's file is also its checkpoint: a rerun resumes it after its last tree.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "handpose/forest/decision_forest.h"
#include "handpose/forest/train_forest.h"

namespace handpose {

// Shard `index` (1-based) of `count`.
struct ForestShard {
  int index = 1;
  int count = 1;
};

// The trees [first, end) (0-based) of a shard of a forest of `trees` trees: near-equal contiguous blocks.
struct TreeRange {
  int first = 0;
  int end = 0;
};
TreeRange ForestShardTrees(int trees, const ForestShard& shard);

// The file a shard of the forest `forest` is trained into: "<forest>.shard-<k>-of-<n>".
std::filesystem::path ForestShardPath(const std::filesystem::path& forest, const ForestShard& shard);

// The settings stored in a shard's file: the forest's, which block of trees the file holds, and how
// many training images they were trained on (which every shard must share).
nlohmann::json ForestShardSettings(const ForestTrainingOptions& options, const ForestShard& shard, std::size_t training_images);

// Trains a shard's trees into ForestShardPath(forest, shard), resuming what an earlier run left there.
DecisionForest TrainForestShard(const std::vector<ForestTrainingImage>& images, const ForestTrainingOptions& options,
                                const ForestShard& shard, const std::filesystem::path& forest,
                                const ProgressCallback& progress = {});

// The whole forest from the files of all `shards` shards beside `forest`, each trained with options
// on as many images as the first. Throws one line naming every shard whose file is missing,
// unfinished, or of other settings or images.
struct MergedForest {
  DecisionForest forest;
  std::size_t training_images = 0;
};
MergedForest MergeForestShards(const std::filesystem::path& forest, const ForestTrainingOptions& options, int shards);

}  // namespace handpose
