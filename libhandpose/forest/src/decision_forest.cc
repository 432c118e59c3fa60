#include "handpose/forest/decision_forest.h"

#include <algorithm>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "handpose/core/binary_file.h"
#include "handpose/core/depth_image.h"
#include "handpose/core/error.h"

namespace handpose {

float DecisionTree::Classify(const cv::Mat& depth, int u, int v, float d, int max_height) const {
  const ForestNode* node = &nodes[0];
  const int limit = max_height > 0 ? max_height : std::numeric_limits<int>::max();
  for (int height = 0; !node->is_leaf() && height < limit; ++height) {
    node = &nodes[static_cast<std::size_t>(FeatureResponse(node->feature, depth, u, v, d) < node->feature.threshold ? node->left
                                                                                                                       : node->right)];
  }
  return node->hand_probability;
}

int DecisionTree::Height() const {
  // Depth of every node from its parent's (nodes are stored parents first).
  std::vector<int> level(nodes.size(), 0);
  int height = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    height = std::max(height, level[i]);
    if (!nodes[i].is_leaf()) {
      level[static_cast<std::size_t>(nodes[i].left)] = level[i] + 1;
      level[static_cast<std::size_t>(nodes[i].right)] = level[i] + 1;
    }
  }
  return height;
}

void ForestInferenceOptions::Check() const {
  CheckInput(stride >= 1 && stride <= 16, "ForestInferenceOptions", "stride must lie in [1, 16]");
  CheckInput(max_height >= 0, "ForestInferenceOptions", "max_height must be >= 0");
  parallel.Check();
}

cv::Mat DecisionForest::HandProbability(const cv::Mat& depth, const ForestInferenceOptions& options) const {
  options.Check();
  CheckDepthImage(depth, "forest");
  CheckInput(!trees_.empty(), "forest", "the forest has no trees");
  const int stride = options.stride;
  const int rows = (depth.rows + stride - 1) / stride, cols = (depth.cols + stride - 1) / stride;
  cv::Mat coarse(rows, cols, CV_32FC1, cv::Scalar(0));
  const float inverse_trees = 1.0f / static_cast<float>(trees_.size());
  ParallelFor(
      0, rows,
      [&](std::int64_t begin, std::int64_t end) {
        for (auto r = static_cast<int>(begin); r < end; ++r) {
          const int v = r * stride;
          const auto* depth_row = depth.ptr<std::uint16_t>(v);
          auto* out = coarse.ptr<float>(r);
          for (int c = 0; c < cols; ++c) {
            const int u = c * stride;
            if (depth_row[u] == 0) continue;
            const auto d = static_cast<float>(depth_row[u]);
            float sum = 0;
            for (const DecisionTree& tree : trees_) sum += tree.Classify(depth, u, v, d, options.max_height);
            out[c] = sum * inverse_trees;
          }
        }
      },
      options.parallel);
  if (stride == 1) return coarse;
  cv::Mat full;
  cv::resize(coarse, full, depth.size(), 0, 0, cv::INTER_NEAREST);
  full.setTo(0, depth == 0);
  return full;
}

void WriteForestFile(const std::filesystem::path& path, const DecisionForest& forest, const nlohmann::json& settings) {
  BinaryWriter writer;
  writer.Write<std::uint64_t>(forest.trees().size());
  for (const DecisionTree& tree : forest.trees()) {
    writer.Write<std::uint64_t>(tree.nodes.size());
    for (const ForestNode& node : tree.nodes) {
      writer.Write<std::uint8_t>(static_cast<std::uint8_t>(node.feature.kind));
      for (float value : {node.feature.du1, node.feature.dv1, node.feature.du2, node.feature.dv2, node.feature.threshold}) {
        writer.Write<float>(value);
      }
      writer.Write<std::int32_t>(node.left);
      writer.Write<std::int32_t>(node.right);
      writer.Write<float>(node.hand_probability);
    }
  }
  nlohmann::json metadata = settings;
  metadata["trees"] = forest.trees().size();
  int height = 0;
  for (const DecisionTree& tree : forest.trees()) height = std::max(height, tree.Height());
  metadata["height"] = height;
  WriteVersionedFile(path, {"forest", kForestFileVersion, metadata, writer.bytes()});
}

DecisionForest ReadForestFile(const std::filesystem::path& path, nlohmann::json* settings) {
  const VersionedFile file = ReadVersionedFile(path, "forest", kForestFileVersion);
  BinaryReader reader(file.payload, path.string());
  const auto trees = reader.Read<std::uint64_t>("tree count");
  if (trees == 0 || trees > 1000) ThrowFileError(path, "holds " + std::to_string(trees) + " trees");
  DecisionForest forest;
  for (std::uint64_t t = 0; t < trees; ++t) {
    DecisionTree tree;
    const auto count = reader.Read<std::uint64_t>("node count");
    if (count == 0 || count > reader.remaining()) ThrowFileError(path, "tree " + std::to_string(t) + " has an impossible node count");
    tree.nodes.resize(count);
    for (std::uint64_t n = 0; n < count; ++n) {
      ForestNode& node = tree.nodes[n];
      const auto kind = reader.Read<std::uint8_t>("feature kind");
      if (kind > 1) ThrowFileError(path, "tree " + std::to_string(t) + " node " + std::to_string(n) + " has an unknown feature kind");
      node.feature.kind = static_cast<FeatureKind>(kind);
      for (float* value : {&node.feature.du1, &node.feature.dv1, &node.feature.du2, &node.feature.dv2, &node.feature.threshold}) {
        *value = reader.Read<float>("feature");
      }
      node.left = reader.Read<std::int32_t>("left child");
      node.right = reader.Read<std::int32_t>("right child");
      node.hand_probability = reader.Read<float>("leaf probability");
      // Children come after their parent, so the walk always ends.
      const bool leaf = node.left < 0 && node.right < 0;
      const bool split = node.left > static_cast<std::int64_t>(n) && node.right > static_cast<std::int64_t>(n) &&
                         node.left < static_cast<std::int64_t>(count) && node.right < static_cast<std::int64_t>(count);
      if (!leaf && !split) ThrowFileError(path, "tree " + std::to_string(t) + " node " + std::to_string(n) + " has invalid children");
    }
    forest.AddTree(std::move(tree));
  }
  reader.ExpectEnd();
  if (settings != nullptr) *settings = file.metadata;
  return forest;
}

}  // namespace handpose
