// A randomized decision forest that labels depth pixels hand or background (paper section 3).
// Each tree is a flat array of nodes (children by index, depth-first), compact and cache friendly;
// a leaf holds P(hand). The forest's answer is the mean over trees.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>

#include "handpose/core/camera.h"
#include "handpose/core/parallel_for.h"
#include "handpose/forest/depth_feature.h"

namespace handpose {

struct ForestNode {
  DepthFeature feature;
  // Children of a split node; -1 for a leaf.
  std::int32_t left = -1;
  std::int32_t right = -1;
  // P(hand) of the training pixels that reached the node (the answer at a leaf).
  float hand_probability = 0;

  bool is_leaf() const { return left < 0; }
};

struct DecisionTree {
  std::vector<ForestNode> nodes;  // nodes[0] is the root

  // P(hand) at pixel (u, v), whose depth d > 0; with max_height > 0, the answer of the node reached
  // at that height (every node keeps the P(hand) of its training pixels), as a shallower tree would.
  // The offsets are multiplied by offset_scale (ForestInferenceOptions::offset_scale).
  float Classify(const cv::Mat& depth, int u, int v, float d, int max_height = 0, float offset_scale = 1) const;
  int Height() const;
};

struct ForestInferenceOptions {
  // Evaluate every stride-th pixel in both directions and upsample (the published code used 4).
  int stride = 1;
  // Evaluate the trees as if cut at this height (0: whole), for learning curves over height.
  int max_height = 0;
  // Early exit on clear background: once the first early_exit_trees trees all give P(hand) <=
  // early_exit_probability, the pixel takes their mean and the remaining trees are skipped. Most
  // pixels of a frame (room, body) are clear background, so 2 saves about a third of the work with
  // 4 trees and half with 8. Pixels that later trees would call hand lose the moderate P(hand) the
  // clean-up's flood fill admits; with the default clean-up (clean_hand_mask.h) that costs nothing
  // measurable (NYU frame 1 keeps all 14 keypoints in its mask, the tracker is level; docs/results.md,
  // "Hand segmentation forest"). 0 evaluates every tree at every pixel.
  int early_exit_trees = 2;
  float early_exit_probability = 0.02f;
  // At a stride above 1: sample the blocks on the hand's boundary (a neighbouring block's answer lies
  // on the other side of refine_threshold) again at refine_stride, so that the mask's outline gets a
  // finer resolution than the interior; docs/results.md, "Hand segmentation forest", has its cost
  // and effect.
  bool refine_boundaries = false;
  int refine_stride = 1;
  float refine_threshold = 0.5f;
  // The features' offsets are pixels of the camera the forest was trained for at 1 mm (synth renders
  // with NYU's camera, fx 588.03); a camera with another focal length sees the same hand at the same
  // distance over ForestOffsetScale(camera) times as many pixels, so the offsets are multiplied by it.
  float offset_scale = 1;
  ParallelOptions parallel;

  void Check() const;
};

class DecisionForest {
 public:
  DecisionForest() = default;
  explicit DecisionForest(std::vector<DecisionTree> trees) : trees_(std::move(trees)) {}

  const std::vector<DecisionTree>& trees() const { return trees_; }
  void AddTree(DecisionTree tree) { trees_.push_back(std::move(tree)); }

  // CV_32FC1 P(hand) of every pixel of a CV_16UC1 depth image (0 where there is no depth).
  cv::Mat HandProbability(const cv::Mat& depth, const ForestInferenceOptions& options = {}) const;
  // The same into `probability`, whose buffer is reused when it already has the size and type (the
  // per-frame form: the full-size output is not allocated again; a stride above 1 still takes a small
  // grid of block answers, 77 KB at 640x480 and stride 4).
  void HandProbability(const cv::Mat& depth, const ForestInferenceOptions& options, cv::Mat& probability) const;

 private:
  // The mean P(hand) over the trees at pixel (u, v) of depth d > 0, with the early exit.
  float PixelHandProbability(const cv::Mat& depth, int u, int v, float d, const ForestInferenceOptions& options) const;

  std::vector<DecisionTree> trees_;
};

// ForestInferenceOptions::offset_scale for frames of this camera: its fx over NYU's, the camera of
// the frames handpose's forests are trained on.
float ForestOffsetScale(const CameraIntrinsics& camera);

// Forest files: versioned binary (kind "forest"), metadata = training settings; docs/formats.md.
inline constexpr int kForestFileVersion = 1;
void WriteForestFile(const std::filesystem::path& path, const DecisionForest& forest, const nlohmann::json& settings);
// The forest and the settings it was trained with.
DecisionForest ReadForestFile(const std::filesystem::path& path, nlohmann::json* settings = nullptr);

}  // namespace handpose
