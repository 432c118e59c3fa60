#include "handpose/forest/forest_shards.h"

#include <string>

#include "handpose/core/error.h"

namespace handpose {
namespace {

std::string ShardName(const ForestShard& shard) { return std::to_string(shard.index) + "/" + std::to_string(shard.count); }

void CheckShard(const ForestShard& shard, int trees) {
  CheckInput(shard.count >= 1 && shard.count <= trees && shard.index >= 1 && shard.index <= shard.count, "train-forest",
             "the shard must be k/n with 1 <= k <= n <= trees");
}

}  // namespace

TreeRange ForestShardTrees(int trees, const ForestShard& shard) {
  CheckShard(shard, trees);
  return {static_cast<int>(static_cast<long long>(shard.index - 1) * trees / shard.count),
          static_cast<int>(static_cast<long long>(shard.index) * trees / shard.count)};
}

std::filesystem::path ForestShardPath(const std::filesystem::path& forest, const ForestShard& shard) {
  return forest.string() + ".shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
}

nlohmann::json ForestShardSettings(const ForestTrainingOptions& options, const ForestShard& shard, std::size_t training_images) {
  const TreeRange range = ForestShardTrees(options.trees, shard);
  nlohmann::json settings = options.ToJson();
  settings["shard"] = {{"index", shard.index},      {"count", shard.count},
                       {"first_tree", range.first}, {"end_tree", range.end},
                       {"training_images", training_images}};
  return settings;
}

DecisionForest TrainForestShard(const std::vector<ForestTrainingImage>& images, const ForestTrainingOptions& options,
                                const ForestShard& shard, const std::filesystem::path& forest, const ProgressCallback& progress) {
  options.Check();
  const TreeRange range = ForestShardTrees(options.trees, shard);
  return TrainDecisionTrees(images, options, range.first, range.end, ForestShardSettings(options, shard, images.size()),
                            ForestShardPath(forest, shard), progress);
}

MergedForest MergeForestShards(const std::filesystem::path& forest, const ForestTrainingOptions& options, int shards) {
  options.Check();
  CheckInput(shards >= 1 && shards <= options.trees, "train-forest", "the shards must number from 1 to the trees");
  std::string problems;
  int unfinished = 0;
  const auto add_problem = [&](const ForestShard& shard, const std::string& text) {
    problems += (problems.empty() ? "" : "; ") + std::string("shard ") + ShardName(shard) + " " + text;
    ++unfinished;
  };
  MergedForest merged;
  bool have_images = false;
  std::error_code ec;
  for (int k = 1; k <= shards; ++k) {
    const ForestShard shard{k, shards};
    const std::filesystem::path path = ForestShardPath(forest, shard);
    const TreeRange range = ForestShardTrees(options.trees, shard);
    if (!std::filesystem::exists(path, ec)) {
      add_problem(shard, "is missing (no " + path.string() + ")");
      continue;
    }
    nlohmann::json settings;
    const DecisionForest part = ReadForestFile(path, &settings);
    settings.erase("height");
    const int done = settings.value("trees", 0);
    settings["trees"] = options.trees;
    // The images' count as the file says it (any other shape of "shard" fails the comparison below).
    std::size_t images = 0;
    const auto shard_json = settings.find("shard");
    if (shard_json != settings.end() && shard_json->is_object()) {
      const auto count = shard_json->find("training_images");
      if (count != shard_json->end() && count->is_number_unsigned()) images = count->get<std::size_t>();
    }
    if (!have_images) {
      merged.training_images = images;
      have_images = true;
    }
    if (settings != ForestShardSettings(options, shard, images)) {
      add_problem(shard, "was trained with other settings (" + path.string() + ")");
    } else if (images != merged.training_images) {
      add_problem(shard, "was trained on " + std::to_string(images) + " images, shard 1/" + std::to_string(shards) + " on " +
                             std::to_string(merged.training_images) + " (" + path.string() + ")");
    } else if (done < range.end - range.first) {
      add_problem(shard, "is not finished (" + path.string() + " holds " + std::to_string(done) + " of its " +
                             std::to_string(range.end - range.first) + " trees)");
    } else {
      for (const DecisionTree& tree : part.trees()) merged.forest.AddTree(tree);
    }
  }
  if (unfinished > 0) {
    ThrowFileError(forest, "cannot be merged: " + problems + "; rerun " + (unfinished == 1 ? "that shard" : "those shards") +
                               ", then the merge");
  }
  return merged;
}

}  // namespace handpose
