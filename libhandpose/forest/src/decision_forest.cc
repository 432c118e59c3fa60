#include "handpose/forest/decision_forest.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "handpose/core/binary_file.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/depth_image.h"
#include "handpose/core/error.h"

namespace handpose {

float DecisionTree::Classify(const cv::Mat& depth, int u, int v, float d, int max_height, float offset_scale) const {
  const ForestNode* node = &nodes[0];
  const int limit = max_height > 0 ? max_height : std::numeric_limits<int>::max();
  const float inverse = offset_scale / d;
  for (int height = 0; !node->is_leaf() && height < limit; ++height) {
    const bool left = FeatureResponse(node->feature, depth, u, v, d, inverse) < node->feature.threshold;
    node = &nodes[static_cast<std::size_t>(left ? node->left : node->right)];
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

float ForestOffsetScale(const CameraIntrinsics& camera) {
  return static_cast<float>(camera.fx / NyuCameraIntrinsics().fx);
}

void ForestInferenceOptions::Check() const {
  CheckInput(stride >= 1 && stride <= 16, "ForestInferenceOptions", "stride must lie in [1, 16]");
  CheckInput(max_height >= 0, "ForestInferenceOptions", "max_height must be >= 0");
  CheckInput(early_exit_trees >= 0, "ForestInferenceOptions", "early_exit_trees must be >= 0");
  CheckInput(early_exit_probability >= 0 && early_exit_probability < 0.5f, "ForestInferenceOptions",
             "early_exit_probability must lie in [0, 0.5)");
  CheckInput(refine_stride >= 1 && refine_stride <= stride, "ForestInferenceOptions",
             "refine_stride must lie in [1, stride]");
  CheckInput(refine_threshold > 0 && refine_threshold < 1, "ForestInferenceOptions", "refine_threshold must lie in (0, 1)");
  CheckInput(std::isfinite(offset_scale) && offset_scale > 0, "ForestInferenceOptions", "offset_scale must be > 0");
  parallel.Check();
}

float DecisionForest::PixelHandProbability(const cv::Mat& depth, int u, int v, float d,
                                           const ForestInferenceOptions& options) const {
  const int tree_count = static_cast<int>(trees_.size());
  // Trees after which the pixel may stop early (tree_count: never).
  const int exit_after =
      options.early_exit_trees > 0 && options.early_exit_trees < tree_count ? options.early_exit_trees : tree_count;
  float sum = 0;
  bool clear_background = true;
  int evaluated = 0;
  while (evaluated < tree_count) {
    const float p =
        trees_[static_cast<std::size_t>(evaluated)].Classify(depth, u, v, d, options.max_height, options.offset_scale);
    sum += p;
    clear_background = clear_background && p <= options.early_exit_probability;
    if (++evaluated == exit_after && clear_background) break;
  }
  return sum / static_cast<float>(evaluated);
}

cv::Mat DecisionForest::HandProbability(const cv::Mat& depth, const ForestInferenceOptions& options) const {
  cv::Mat probability;
  HandProbability(depth, options, probability);
  return probability;
}

void DecisionForest::HandProbability(const cv::Mat& depth, const ForestInferenceOptions& options,
                                     cv::Mat& probability) const {
  options.Check();
  CheckDepthImage(depth, "forest");
  CheckInput(!trees_.empty(), "forest", "the forest has no trees");
  probability.create(depth.size(), CV_32FC1);  // reuses the caller's buffer when it fits
  const int stride = options.stride;
  const int block_rows = (depth.rows + stride - 1) / stride, block_cols = (depth.cols + stride - 1) / stride;
  const auto at_sample = [&](int u, int v) {
    const std::uint16_t d = depth.ptr<std::uint16_t>(v)[u];
    return d == 0 ? 0.0f : PixelHandProbability(depth, u, v, static_cast<float>(d), options);
  };
  if (stride == 1) {
    ParallelFor(
        0, depth.rows,
        [&](std::int64_t begin, std::int64_t end) {
          for (auto v = static_cast<int>(begin); v < end; ++v) {
            auto* out = probability.ptr<float>(v);
            for (int u = 0; u < depth.cols; ++u) out[u] = at_sample(u, v);
          }
        },
        options.parallel);
    return;
  }
  // The answer at the top-left pixel of every stride x stride block ...
  std::vector<float> coarse(static_cast<std::size_t>(block_rows) * static_cast<std::size_t>(block_cols));
  ParallelFor(
      0, block_rows,
      [&](std::int64_t begin, std::int64_t end) {
        for (auto r = static_cast<int>(begin); r < end; ++r) {
          for (int c = 0; c < block_cols; ++c) coarse[static_cast<std::size_t>(r * block_cols + c)] = at_sample(c * stride, r * stride);
        }
      },
      options.parallel);
  // ... fills its block (nearest-neighbour upsampling), except in blocks on the hand's boundary (one
  // of the 8 neighbouring blocks falls on the other side of the threshold), which are sampled again
  // at refine_stride when refine_boundaries is set. Pixels without depth get 0.
  const auto coarse_at = [&](int r, int c) { return coarse[static_cast<std::size_t>(r * block_cols + c)]; };
  const auto on_boundary = [&](int r, int c) {
    const bool hand = coarse_at(r, c) > options.refine_threshold;
    for (int nr = std::max(r - 1, 0); nr <= std::min(r + 1, block_rows - 1); ++nr) {
      for (int nc = std::max(c - 1, 0); nc <= std::min(c + 1, block_cols - 1); ++nc) {
        if ((coarse_at(nr, nc) > options.refine_threshold) != hand) return true;
      }
    }
    return false;
  };
  ParallelFor(
      0, block_rows,
      [&](std::int64_t begin, std::int64_t end) {
        for (auto r = static_cast<int>(begin); r < end; ++r) {
          const int v = r * stride, v_end = std::min(v + stride, depth.rows);
          for (int c = 0; c < block_cols; ++c) {
            const int u = c * stride, u_end = std::min(u + stride, depth.cols);
            // Boundary blocks are sampled again at refine_stride, every sub-block filled from its own sample.
            const bool refine = options.refine_boundaries && on_boundary(r, c);
            const int step = refine ? options.refine_stride : stride;
            for (int sy = v; sy < v_end; sy += step) {
              for (int sx = u; sx < u_end; sx += step) {
                const float answer = sx == u && sy == v ? coarse_at(r, c) : at_sample(sx, sy);
                for (int y = sy; y < std::min(sy + step, v_end); ++y) {
                  const auto* depth_row = depth.ptr<std::uint16_t>(y);
                  auto* out = probability.ptr<float>(y);
                  for (int x = sx; x < std::min(sx + step, u_end); ++x) out[x] = depth_row[x] == 0 ? 0.0f : answer;
                }
              }
            }
          }
        }
      },
      options.parallel);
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
  WriteVersionedFile(path, {"forest", kForestFileVersion, metadata, writer.TakeBytes()});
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
