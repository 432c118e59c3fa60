#include "handpose/forest/train_forest.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "handpose/core/error.h"
#include "handpose/core/random.h"

namespace handpose {
namespace {

struct Sample {
  std::int32_t image;
  std::int16_t u, v;
  float depth;
  // How many pixels of its image and class this sample stands for: classes are sampled evenly for
  // variety, and weighted back to their real frequencies so that leaves hold the true P(hand).
  float weight;
  std::uint8_t hand;
};

double Entropy(const std::array<double, 2>& counts) {
  const double total = counts[0] + counts[1];
  if (total <= 0) return 0;
  double h = 0;
  for (double c : counts) {
    if (c > 0) h -= (c / total) * std::log2(c / total);
  }
  return h;
}

// Focal length (pixels) that turns the near-background radius into pixels; PrimeSense's, which is
// close enough for any VGA depth camera for choosing where to sample.
constexpr double kNominalFocalPx = 588.0;

// Streams: tree t's bootstrap and pixel sampling, and node n of tree t's candidates.
std::uint64_t BootstrapStream(int tree) { return (static_cast<std::uint64_t>(tree) << 40) | 1u; }
std::uint64_t NodeStream(int tree, std::size_t node) { return (static_cast<std::uint64_t>(tree) << 40) | (2u + node); }

// Where the hand is in an image: the mean pixel and the median depth of its mask (count 0: no hand).
struct HandExtent {
  double u = 0, v = 0, depth = 0;
  std::size_t count = 0;
};

HandExtent FindHand(const ForestTrainingImage& image, std::vector<std::uint16_t>& depths) {
  HandExtent hand;
  depths.clear();
  for (int v = 0; v < image.depth.rows; ++v) {
    const auto* d = image.depth.ptr<std::uint16_t>(v);
    const auto* m = image.mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < image.depth.cols; ++u) {
      if (d[u] == 0 || m[u] == 0) continue;
      hand.u += u;
      hand.v += v;
      depths.push_back(d[u]);
    }
  }
  hand.count = depths.size();
  if (hand.count == 0) return hand;
  hand.u /= static_cast<double>(hand.count);
  hand.v /= static_cast<double>(hand.count);
  std::nth_element(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2), depths.end());
  hand.depth = depths[depths.size() / 2];
  return hand;
}

// Per image: pixels_per_class hand pixels and as many background pixels, a near_background_share of
// those from the background near the hand (the forearm, the body behind it: the hard cases) and the
// rest from anywhere; each stratum weighted back to its real size.
std::vector<Sample> DrawSamples(const std::vector<ForestTrainingImage>& images, const ForestTrainingOptions& options, int tree) {
  Rng rng(options.seed, BootstrapStream(tree));
  std::vector<Sample> samples;
  enum Stratum { kBackground = 0, kHand = 1, kNearBackground = 2 };
  std::vector<std::pair<int, int>> pixels[3];
  std::vector<std::uint16_t> depths;
  const auto near_count = static_cast<std::size_t>(std::lround(options.near_background_share * options.pixels_per_class));
  for (std::size_t draw = 0; draw < images.size(); ++draw) {
    const auto index = static_cast<std::int32_t>(rng.UniformIndex(images.size()));
    const ForestTrainingImage& image = images[static_cast<std::size_t>(index)];
    const HandExtent hand = FindHand(image, depths);
    // The near region: within the radius of the hand's centre in the image and in depth.
    const double radius_px = hand.count > 0 ? options.near_background_radius_mm * kNominalFocalPx / hand.depth : 0;
    for (auto& list : pixels) list.clear();
    for (int v = 0; v < image.depth.rows; ++v) {
      const auto* d = image.depth.ptr<std::uint16_t>(v);
      const auto* m = image.mask.ptr<std::uint8_t>(v);
      for (int u = 0; u < image.depth.cols; ++u) {
        if (d[u] == 0) continue;
        if (m[u] != 0) {
          pixels[kHand].emplace_back(u, v);
        } else if (hand.count > 0 && std::abs(d[u] - hand.depth) < options.near_background_radius_mm &&
                   std::hypot(u - hand.u, v - hand.v) < radius_px) {
          pixels[kNearBackground].emplace_back(u, v);
        } else {
          pixels[kBackground].emplace_back(u, v);
        }
      }
    }
    const std::size_t wanted[3] = {
        static_cast<std::size_t>(options.pixels_per_class) - std::min(near_count, pixels[kNearBackground].size()),
        static_cast<std::size_t>(options.pixels_per_class), near_count};
    for (int stratum = 0; stratum < 3; ++stratum) {
      auto& candidates = pixels[stratum];
      const std::size_t take = std::min(candidates.size(), wanted[stratum]);
      // Partial Fisher-Yates: the first `take` entries become a uniform sample without replacement.
      for (std::size_t i = 0; i < take; ++i) {
        std::swap(candidates[i], candidates[i + rng.UniformIndex(candidates.size() - i)]);
        const auto [u, v] = candidates[i];
        samples.push_back({index, static_cast<std::int16_t>(u), static_cast<std::int16_t>(v),
                           static_cast<float>(image.depth.ptr<std::uint16_t>(v)[u]),
                           static_cast<float>(candidates.size()) / static_cast<float>(take),
                           static_cast<std::uint8_t>(stratum == kHand ? 1 : 0)});
      }
    }
  }
  return samples;
}

}  // namespace

void ForestTrainingOptions::Check() const {
  CheckInput(trees >= 1 && trees <= 1000, "ForestTrainingOptions", "trees must lie in [1, 1000]");
  CheckInput(max_height >= 1 && max_height <= 60, "ForestTrainingOptions", "max_height must lie in [1, 60]");
  CheckInput(candidates >= 1, "ForestTrainingOptions", "candidates must be >= 1");
  CheckInput(pixels_per_class >= 1, "ForestTrainingOptions", "pixels_per_class must be >= 1");
  CheckInput(min_samples >= 2, "ForestTrainingOptions", "min_samples must be >= 2");
  CheckInput(near_background_share >= 0 && near_background_share <= 1, "ForestTrainingOptions",
             "near_background_share must lie in [0, 1]");
  CheckInput(near_background_radius_mm > 0, "ForestTrainingOptions", "near_background_radius_mm must be positive");
  features.Check();
  parallel.Check();
}

nlohmann::json ForestTrainingOptions::ToJson() const {
  return {{"trees", trees},
          {"max_height", max_height},
          {"candidates", candidates},
          {"pixels_per_class", pixels_per_class},
          {"min_samples", min_samples},
          {"near_background_share", near_background_share},
          {"near_background_radius_mm", near_background_radius_mm},
          {"seed", seed},
          {"features",
           {{"min_offset", features.min_offset}, {"max_offset", features.max_offset}, {"offset_levels", features.offset_levels},
            {"min_threshold", features.min_threshold}, {"max_threshold", features.max_threshold},
            {"threshold_levels", features.threshold_levels}, {"two_offset_share", features.two_offset_share}}}};
}

double InformationGain(const std::array<double, 2>& left, const std::array<double, 2>& right) {
  const std::array<double, 2> parent = {left[0] + right[0], left[1] + right[1]};
  const double n = parent[0] + parent[1], nl = left[0] + left[1], nr = right[0] + right[1];
  if (n <= 0) return 0;
  return Entropy(parent) - (nl / n) * Entropy(left) - (nr / n) * Entropy(right);
}

DecisionTree TrainDecisionTree(const std::vector<ForestTrainingImage>& images, const ForestTrainingOptions& options, int tree_index) {
  options.Check();
  CheckInput(!images.empty(), "train-forest", "no training images");
  for (std::size_t i = 0; i < images.size(); ++i) {
    CheckInput(images[i].depth.type() == CV_16UC1 && images[i].mask.type() == CV_8UC1 &&
                   images[i].depth.size() == images[i].mask.size() && images[i].depth.cols < 32768 && images[i].depth.rows < 32768,
               "train-forest", "image " + std::to_string(i) + " needs CV_16UC1 depth and a CV_8UC1 mask of its size");
  }
  std::vector<Sample> samples = DrawSamples(images, options, tree_index);
  CheckInput(!samples.empty(), "train-forest", "the training images hold no pixels with depth");

  DecisionTree tree;
  struct Pending {
    std::size_t node;
    std::size_t begin, end;
    int height;
  };
  tree.nodes.emplace_back();
  std::vector<Pending> stack = {{0, 0, samples.size(), 0}};
  // A node samples offset pairs and scores every threshold of the discrete set for each (one response
  // per pixel, binned): `candidates` weak learners = offset pairs x thresholds.
  const std::vector<float> thresholds = FeatureThresholds(options.features);
  const std::size_t bins = thresholds.size() + 1;
  const std::size_t offset_pairs = std::max<std::size_t>(1, static_cast<std::size_t>(options.candidates) / thresholds.size());
  std::vector<DepthFeature> candidates(offset_pairs);
  std::vector<double> gains(candidates.size());
  while (!stack.empty()) {
    const Pending pending = stack.back();
    stack.pop_back();
    const std::size_t n = pending.end - pending.begin;
    std::array<double, 2> counts = {0, 0};
    for (std::size_t i = pending.begin; i < pending.end; ++i) counts[samples[i].hand] += samples[i].weight;
    tree.nodes[pending.node].hand_probability = static_cast<float>(counts[1] / (counts[0] + counts[1]));
    if (pending.height >= options.max_height || n < static_cast<std::size_t>(options.min_samples) || counts[0] == 0 ||
        counts[1] == 0) {
      continue;  // a leaf
    }
    Rng rng(options.seed, NodeStream(tree_index, pending.node));
    for (DepthFeature& feature : candidates) feature = SampleDepthFeature(options.features, rng);
    ParallelFor(
        0, static_cast<std::int64_t>(candidates.size()),
        [&](std::int64_t first, std::int64_t last) {
          // histogram[b] = class weights of the pixels whose response lies in [thresholds[b-1], thresholds[b]).
          std::vector<std::array<double, 2>> histogram(bins);
          for (std::int64_t c = first; c < last; ++c) {
            DepthFeature& feature = candidates[static_cast<std::size_t>(c)];
            std::fill(histogram.begin(), histogram.end(), std::array<double, 2>{0, 0});
            for (std::size_t i = pending.begin; i < pending.end; ++i) {
              const Sample& s = samples[i];
              const float response = FeatureResponse(feature, images[static_cast<std::size_t>(s.image)].depth, s.u, s.v, s.depth);
              const auto bin = static_cast<std::size_t>(std::upper_bound(thresholds.begin(), thresholds.end(), response) - thresholds.begin());
              histogram[bin][s.hand] += s.weight;
            }
            // A pixel goes left when response < thresholds[j], i.e. when its bin is <= j.
            // Thresholds in one gap between responses split alike; of a run of equal best gains the
            // middle one is kept, for the widest margin on unseen pixels.
            std::array<double, 2> left = {0, 0};
            double best_gain = -1;
            std::size_t first_best = 0, last_best = 0;
            for (std::size_t j = 0; j < thresholds.size(); ++j) {
              left[0] += histogram[j][0];
              left[1] += histogram[j][1];
              const std::array<double, 2> right = {counts[0] - left[0], counts[1] - left[1]};
              if (left[0] + left[1] <= 0 || right[0] + right[1] <= 1e-9 * (counts[0] + counts[1])) continue;
              const double gain = InformationGain(left, right);
              if (gain > best_gain + 1e-12) {
                best_gain = gain;
                first_best = last_best = j;
              } else if (gain >= best_gain - 1e-12 && last_best + 1 == j) {
                last_best = j;
              }
            }
            feature.threshold = thresholds[(first_best + last_best + 1) / 2];
            gains[static_cast<std::size_t>(c)] = best_gain;
          }
        },
        options.parallel);
    const auto best = static_cast<std::size_t>(std::max_element(gains.begin(), gains.end()) - gains.begin());
    if (gains[best] <= 0) continue;  // no candidate separates anything: a leaf
    const DepthFeature feature = candidates[best];
    const auto middle = std::stable_partition(samples.begin() + static_cast<std::ptrdiff_t>(pending.begin),
                                              samples.begin() + static_cast<std::ptrdiff_t>(pending.end), [&](const Sample& s) {
                                                return FeatureResponse(feature, images[static_cast<std::size_t>(s.image)].depth, s.u,
                                                                       s.v, s.depth) < feature.threshold;
                                              });
    const auto split = static_cast<std::size_t>(middle - samples.begin());
    ForestNode& node = tree.nodes[pending.node];
    node.feature = feature;
    node.left = static_cast<std::int32_t>(tree.nodes.size());
    node.right = static_cast<std::int32_t>(tree.nodes.size() + 1);
    tree.nodes.emplace_back();
    tree.nodes.emplace_back();
    // Right first on the stack, so the left subtree is built first (a fixed order).
    stack.push_back({static_cast<std::size_t>(tree.nodes[pending.node].right), split, pending.end, pending.height + 1});
    stack.push_back({static_cast<std::size_t>(tree.nodes[pending.node].left), pending.begin, split, pending.height + 1});
  }
  return tree;
}

DecisionForest TrainDecisionForest(const std::vector<ForestTrainingImage>& images, const ForestTrainingOptions& options,
                                   const std::filesystem::path& checkpoint, const ProgressCallback& progress) {
  options.Check();
  DecisionForest forest;
  std::error_code ec;
  if (!checkpoint.empty() && std::filesystem::exists(checkpoint, ec)) {
    nlohmann::json settings;
    DecisionForest previous = ReadForestFile(checkpoint, &settings);
    nlohmann::json expected = options.ToJson();
    settings.erase("height");
    const int done = settings.value("trees", 0);
    settings["trees"] = options.trees;
    if (settings != expected) {
      ThrowFileError(checkpoint, "is a checkpoint of a training with other settings; remove it or use the same options");
    }
    for (int t = 0; t < std::min(done, options.trees); ++t) forest.AddTree(previous.trees()[static_cast<std::size_t>(t)]);
  }
  for (int t = static_cast<int>(forest.trees().size()); t < options.trees; ++t) {
    forest.AddTree(TrainDecisionTree(images, options, t));
    if (!checkpoint.empty()) {
      nlohmann::json settings = options.ToJson();
      WriteForestFile(checkpoint, forest, settings);
    }
    if (progress) progress(t + 1, options.trees);
  }
  return forest;
}

}  // namespace handpose
