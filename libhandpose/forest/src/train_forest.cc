#include "handpose/forest/train_forest.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "handpose/core/error.h"
#include "handpose/core/random.h"
#include "handpose/forest/threshold_bin_search.h"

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

// Per image: pixels_per_class hand pixels and background_per_hand times as many background pixels,
// a near_background_share of those from the background near the hand (the forearm, the body behind
// it: the hard cases) and the rest from anywhere; each stratum weighted back to its real size.
std::vector<Sample> DrawSamples(const std::vector<ForestTrainingImage>& images, const ForestTrainingOptions& options, int tree) {
  Rng rng(options.seed, BootstrapStream(tree));
  std::vector<Sample> samples;
  enum Stratum { kBackground = 0, kHand = 1, kNearBackground = 2 };
  std::vector<std::pair<int, int>> pixels[3];
  std::vector<std::uint16_t> depths;
  const auto background_count =
      static_cast<std::size_t>(std::lround(options.background_per_hand * options.pixels_per_class));
  const auto near_count = static_cast<std::size_t>(std::lround(options.near_background_share * static_cast<double>(background_count)));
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
        background_count - std::min(near_count, pixels[kNearBackground].size()),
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

// The best threshold of one candidate from its response histogram (histogram[b] = class weights of
// the pixels whose response lies in [thresholds[b-1], thresholds[b])), and its information gain (-1
// when no threshold puts pixels on both sides). A pixel goes left when response < thresholds[j], i.e.
// when its bin is <= j. Thresholds in one gap between responses split alike; of a run of equal best
// gains the middle one is kept, for the widest margin on unseen pixels.
double BestThreshold(const std::array<double, 2>* histogram, const std::vector<float>& thresholds,
                     const std::array<double, 2>& counts, float* threshold) {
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
  *threshold = thresholds[(first_best + last_best + 1) / 2];
  return best_gain;
}

// Adds the pixels samples[order[begin..end)] to the histograms of `count` candidates (histograms[c *
// bins + b]: the class weights of candidate c's bin b). Pixel by pixel, every candidate for each: the
// candidates' reads of one pixel fall in one image, which stays in the cache, and the pixel's own
// values are looked up once. Each histogram still receives the pixels in order.
void AddBlockToHistograms(const std::vector<Sample>& samples, const std::vector<std::size_t>& order, std::size_t begin,
                          std::size_t end, const std::vector<ForestTrainingImage>& images, const DepthFeature* candidates,
                          std::size_t count, const ThresholdBinSearch& bin_search, std::array<double, 2>* histograms,
                          std::size_t bins) {
  for (std::size_t j = begin; j < end; ++j) {
    const Sample& s = samples[order[j]];
    const cv::Mat& depth = images[static_cast<std::size_t>(s.image)].depth;
    const double weight = s.weight;
    std::array<double, 2>* histogram = histograms;
    for (std::size_t c = 0; c < count; ++c, histogram += bins) {
      const float response = FeatureResponse(candidates[c], depth, s.u, s.v, s.depth);
      histogram[bin_search.Bin(response)][s.hand] += weight;
    }
  }
}

// order[begin, end) are pixels of node number `node` of a pass.
struct SampleGroup {
  std::size_t node, begin, end;
};

// Pixels a block of a node is scored on by all its candidates before the next block: about two
// images' worth, whose depth stays in the cache while the candidates read it.
constexpr std::size_t kSamplesPerBlock = 4096;
// Tasks a round is cut into (blocks x shares of their candidates), enough to keep the cores busy.
constexpr std::size_t kTasksPerRound = 32;

// A node of the level being grown: where it is in the tree, its height, and its pixels' class
// weights and count.
struct OpenNode {
  std::size_t node;
  int height;
  std::array<double, 2> counts;
  std::size_t pixels;
};

// The tree renumbered as the depth-first trainer numbered it: nodes taken in depth-first order, left
// subtree first, each split's two children placed side by side when their parent is taken. A walk
// from the root then reads nearby memory on its first steps whichever way it goes, and the layout
// does not depend on the order training grew the nodes in.
DecisionTree InDepthFirstLayout(const DecisionTree& grown) {
  DecisionTree tree;
  tree.nodes.reserve(grown.nodes.size());
  tree.nodes.push_back(grown.nodes[0]);
  std::vector<std::pair<std::size_t, std::size_t>> stack = {{0, 0}};  // (grown index, new index)
  while (!stack.empty()) {
    const auto [from, to] = stack.back();
    stack.pop_back();
    const ForestNode& node = grown.nodes[from];
    if (node.left < 0) continue;
    const auto left = static_cast<std::int32_t>(tree.nodes.size());
    tree.nodes.push_back(grown.nodes[static_cast<std::size_t>(node.left)]);
    tree.nodes.push_back(grown.nodes[static_cast<std::size_t>(node.right)]);
    tree.nodes[to].left = left;
    tree.nodes[to].right = left + 1;
    stack.push_back({static_cast<std::size_t>(node.right), static_cast<std::size_t>(left + 1)});
    stack.push_back({static_cast<std::size_t>(node.left), static_cast<std::size_t>(left)});
  }
  return tree;
}

}  // namespace

void ForestTrainingOptions::Check() const {
  CheckInput(trees >= 1 && trees <= 1000, "ForestTrainingOptions", "trees must lie in [1, 1000]");
  CheckInput(max_height >= 1 && max_height <= 60, "ForestTrainingOptions", "max_height must lie in [1, 60]");
  CheckInput(candidates >= 1, "ForestTrainingOptions", "candidates must be >= 1");
  CheckInput(pixels_per_class >= 1, "ForestTrainingOptions", "pixels_per_class must be >= 1");
  CheckInput(min_samples >= 2, "ForestTrainingOptions", "min_samples must be >= 2");
  CheckInput(max_histogram_bytes > 0, "ForestTrainingOptions", "max_histogram_bytes must be positive");
  CheckInput(background_per_hand > 0 && std::isfinite(background_per_hand), "ForestTrainingOptions",
             "background_per_hand must be positive");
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
          {"background_per_hand", background_per_hand},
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
  // In image order, so that every pass reads the images one after the other.
  std::stable_sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.image < b.image; });
  // image_begin[k]..image_begin[k+1]: the samples of image k.
  std::vector<std::size_t> image_begin(images.size() + 1, 0);
  for (const Sample& s : samples) ++image_begin[static_cast<std::size_t>(s.image) + 1];
  for (std::size_t k = 0; k < images.size(); ++k) image_begin[k + 1] += image_begin[k];

  // A node samples offset pairs and scores every threshold of the discrete set for each (one response
  // per pixel, binned): `candidates` weak learners = offset pairs x thresholds.
  const std::vector<float> thresholds = FeatureThresholds(options.features);
  const ThresholdBinSearch bin_search(thresholds);
  const std::size_t bins = thresholds.size() + 1;
  const std::size_t offset_pairs = std::max<std::size_t>(1, static_cast<std::size_t>(options.candidates) / thresholds.size());
  const std::size_t node_bytes = offset_pairs * (bins * sizeof(std::array<double, 2>) + sizeof(DepthFeature));
  const std::size_t nodes_per_pass = std::max<std::size_t>(1, options.max_histogram_bytes / node_bytes);

  DecisionTree tree;
  tree.nodes.emplace_back();
  // The level being grown, and each sample's node in it (-1: the sample is in a leaf).
  std::vector<OpenNode> level;
  std::vector<std::int32_t> slot(samples.size(), 0);
  {
    std::array<double, 2> counts = {0, 0};
    for (const Sample& s : samples) counts[s.hand] += s.weight;
    level.push_back({0, 0, counts, samples.size()});
  }
  std::vector<DepthFeature> candidates, chosen;
  std::vector<std::array<double, 2>> histograms;
  std::vector<double> gains;
  std::vector<std::size_t> order;                    // a chunk's samples, by node
  std::vector<SampleGroup> groups, round;            // runs of `order` of one node; one round's blocks
  const std::size_t images_per_chunk = options.images_per_chunk == 0 ? images.size() : options.images_per_chunk;
  while (!level.empty()) {
    // Nodes become leaves at their height limit, when small or pure; the rest are scored.
    std::vector<std::int32_t> scored_slot(level.size(), -1);
    std::vector<std::size_t> scored;
    for (std::size_t n = 0; n < level.size(); ++n) {
      const OpenNode& open = level[n];
      tree.nodes[open.node].hand_probability = static_cast<float>(open.counts[1] / (open.counts[0] + open.counts[1]));
      if (open.height >= options.max_height || open.pixels < static_cast<std::size_t>(options.min_samples) ||
          open.counts[0] == 0 || open.counts[1] == 0) {
        continue;
      }
      scored_slot[n] = static_cast<std::int32_t>(scored.size());
      scored.push_back(n);
    }
    chosen.assign(scored.size(), DepthFeature{});
    std::vector<double> chosen_gain(scored.size(), -1);
    // The scored nodes, as many at a time as their histograms fit in max_histogram_bytes; each group
    // costs one pass over the images.
    for (std::size_t pass_begin = 0; pass_begin < scored.size(); pass_begin += nodes_per_pass) {
      const std::size_t pass_nodes = std::min(nodes_per_pass, scored.size() - pass_begin);
      candidates.resize(pass_nodes * offset_pairs);
      for (std::size_t p = 0; p < pass_nodes; ++p) {
        Rng rng(options.seed, NodeStream(tree_index, level[scored[pass_begin + p]].node));
        for (std::size_t c = 0; c < offset_pairs; ++c) candidates[p * offset_pairs + c] = SampleDepthFeature(options.features, rng);
      }
      histograms.assign(pass_nodes * offset_pairs * bins, {0, 0});
      for (std::size_t chunk = 0; chunk < images.size(); chunk += images_per_chunk) {
        // The chunk's samples of this pass's nodes, grouped by node (in sample order within a node,
        // which is image order).
        const std::size_t chunk_end = std::min(images.size(), chunk + images_per_chunk);
        order.clear();
        for (std::size_t i = image_begin[chunk]; i < image_begin[chunk_end]; ++i) {
          if (slot[i] < 0) continue;
          const std::int32_t q = scored_slot[static_cast<std::size_t>(slot[i])];
          if (q >= 0 && static_cast<std::size_t>(q) >= pass_begin && static_cast<std::size_t>(q) < pass_begin + pass_nodes) {
            order.push_back(i);
          }
        }
        if (order.empty()) continue;
        auto pass_node = [&](std::size_t i) {
          return static_cast<std::size_t>(scored_slot[static_cast<std::size_t>(slot[i])]) - pass_begin;
        };
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pass_node(a) < pass_node(b); });
        groups.clear();
        for (std::size_t j = 0; j < order.size(); ++j) {
          if (j == 0 || pass_node(order[j]) != pass_node(order[j - 1])) groups.push_back({pass_node(order[j]), j, j});
          groups.back().end = j + 1;
        }
        // Round r scores block r (kSamplesPerBlock samples) of every group that has one: a block's
        // images stay in the cache while all candidates of its node read them, and blocks of one
        // node follow each other, so every histogram has one writer at a time, adding its pixels in
        // order — the sums are the same for any thread count, chunk or block size.
        for (std::size_t round_begin = 0;; round_begin += kSamplesPerBlock) {
          round.clear();
          for (const SampleGroup& group : groups) {
            if (group.begin + round_begin < group.end) {
              round.push_back({group.node, group.begin + round_begin, std::min(group.end, group.begin + round_begin + kSamplesPerBlock)});
            }
          }
          if (round.empty()) break;
          const std::size_t shares = std::clamp<std::size_t>(kTasksPerRound / round.size(), 1, offset_pairs);
          ParallelFor(
              0, static_cast<std::int64_t>(round.size() * shares),
              [&](std::int64_t first, std::int64_t last) {
                for (std::int64_t task = first; task < last; ++task) {
                  const SampleGroup& block = round[static_cast<std::size_t>(task) / shares];
                  const std::size_t share = static_cast<std::size_t>(task) % shares;
                  const std::size_t first_candidate = block.node * offset_pairs + offset_pairs * share / shares;
                  const std::size_t last_candidate = block.node * offset_pairs + offset_pairs * (share + 1) / shares;
                  AddBlockToHistograms(samples, order, block.begin, block.end, images, candidates.data() + first_candidate,
                                       last_candidate - first_candidate, bin_search, histograms.data() + first_candidate * bins, bins);
                }
              },
              options.parallel);
        }
      }
      gains.assign(pass_nodes * offset_pairs, -1);
      ParallelFor(
          0, static_cast<std::int64_t>(pass_nodes * offset_pairs),
          [&](std::int64_t first, std::int64_t last) {
            for (std::int64_t t = first; t < last; ++t) {
              const auto pc = static_cast<std::size_t>(t);
              const std::array<double, 2>& counts = level[scored[pass_begin + pc / offset_pairs]].counts;
              gains[pc] = BestThreshold(histograms.data() + pc * bins, thresholds, counts, &candidates[pc].threshold);
            }
          },
          options.parallel);
      for (std::size_t p = 0; p < pass_nodes; ++p) {
        const auto first = gains.begin() + static_cast<std::ptrdiff_t>(p * offset_pairs);
        const auto best = static_cast<std::size_t>(std::max_element(first, first + static_cast<std::ptrdiff_t>(offset_pairs)) - gains.begin());
        chosen[pass_begin + p] = candidates[best];
        chosen_gain[pass_begin + p] = gains[best];
      }
    }
    // Split the nodes whose best candidate separates anything (the others are leaves), and send each
    // of their pixels to a child: children are numbered in the order of their parents, left first.
    std::vector<OpenNode> next;
    std::vector<std::int32_t> left_slot(scored.size(), -1);
    for (std::size_t q = 0; q < scored.size(); ++q) {
      if (chosen_gain[q] <= 0) continue;
      const OpenNode& open = level[scored[q]];
      ForestNode& node = tree.nodes[open.node];
      node.feature = chosen[q];
      node.left = static_cast<std::int32_t>(tree.nodes.size());
      node.right = node.left + 1;
      left_slot[q] = static_cast<std::int32_t>(next.size());
      next.push_back({static_cast<std::size_t>(node.left), open.height + 1, {0, 0}, 0});
      next.push_back({static_cast<std::size_t>(node.right), open.height + 1, {0, 0}, 0});
      tree.nodes.emplace_back();
      tree.nodes.emplace_back();
    }
    ParallelFor(
        0, static_cast<std::int64_t>(images.size()),
        [&](std::int64_t first, std::int64_t last) {
          for (std::int64_t k = first; k < last; ++k) {
            for (std::size_t i = image_begin[static_cast<std::size_t>(k)]; i < image_begin[static_cast<std::size_t>(k) + 1]; ++i) {
              if (slot[i] < 0) continue;
              const std::int32_t q = scored_slot[static_cast<std::size_t>(slot[i])];
              if (q < 0 || left_slot[static_cast<std::size_t>(q)] < 0) {
                slot[i] = -1;  // in a leaf now
                continue;
              }
              const Sample& s = samples[i];
              const DepthFeature& feature = chosen[static_cast<std::size_t>(q)];
              const bool right = !(FeatureResponse(feature, images[static_cast<std::size_t>(k)].depth, s.u, s.v, s.depth) < feature.threshold);
              slot[i] = left_slot[static_cast<std::size_t>(q)] + (right ? 1 : 0);
            }
          }
        },
        options.parallel);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (slot[i] < 0) continue;
      OpenNode& child = next[static_cast<std::size_t>(slot[i])];
      child.counts[samples[i].hand] += samples[i].weight;
      ++child.pixels;
    }
    level = std::move(next);
  }
  return InDepthFirstLayout(tree);
}

DecisionForest TrainDecisionTrees(const std::vector<ForestTrainingImage>& images, const ForestTrainingOptions& options, int first,
                                  int end, const nlohmann::json& settings, const std::filesystem::path& checkpoint,
                                  const ProgressCallback& progress) {
  options.Check();
  CheckInput(first >= 0 && first <= end && end <= options.trees, "train-forest", "the trees must lie within the forest");
  DecisionForest forest;
  std::error_code ec;
  if (!checkpoint.empty() && std::filesystem::exists(checkpoint, ec)) {
    nlohmann::json stored;
    const DecisionForest previous = ReadForestFile(checkpoint, &stored);
    stored.erase("height");
    const int done = stored.value("trees", 0);
    stored["trees"] = options.trees;
    if (stored != settings) {
      ThrowFileError(checkpoint, "is a checkpoint of a training with other settings; remove it or use the same options");
    }
    for (int t = 0; t < std::min(done, end - first); ++t) forest.AddTree(previous.trees()[static_cast<std::size_t>(t)]);
  }
  for (int t = first + static_cast<int>(forest.trees().size()); t < end; ++t) {
    forest.AddTree(TrainDecisionTree(images, options, t));
    if (!checkpoint.empty()) WriteForestFile(checkpoint, forest, settings);
    if (progress) progress(t + 1 - first, end - first);
  }
  return forest;
}

DecisionForest TrainDecisionForest(const std::vector<ForestTrainingImage>& images, const ForestTrainingOptions& options,
                                   const std::filesystem::path& checkpoint, const ProgressCallback& progress) {
  return TrainDecisionTrees(images, options, 0, options.trees, options.ToJson(), checkpoint, progress);
}

}  // namespace handpose
