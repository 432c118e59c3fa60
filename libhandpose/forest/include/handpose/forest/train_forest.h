// Training the hand/background forest (paper section 3): every tree sees its own bootstrap of the
// training images, from which a balanced sample of hand and background pixels is drawn (and weighted
// back to the classes' real frequencies, so that leaves hold calibrated P(hand)); nodes are
// split by the best of `candidates` random weak learners by information gain (Shannon entropy over
// the two labels), until max_height or too few pixels. A weak learner is an offset pair and a
// threshold; a node draws candidates / |thresholds| offset pairs and scores each against the whole
// discrete threshold set from one histogram of its responses (as Shotton et al. do), so 10,000
// learners cost about 200 response evaluations per pixel.
//
// Trees grow breadth first, a level at a time, with histogram accumulation: one pass over the images,
// in order and images_per_chunk at a time, adds every pixel's responses to the histograms of its
// node's candidates, and a second sends the pixels of the split nodes to their children, so an image
// is read twice a level whatever the number of nodes (and a set paged from disk,
// forest_training_set.h, is read sequentially); a level whose histograms exceed
// max_histogram_bytes takes several passes. Within a chunk the (node, candidate) pairs are scored in
// parallel, each histogram by one thread in pixel order, and every random draw comes from a stream of (seed, tree, node), so a tree is the same
// for any thread count and memory limit, and tree k does not depend on trees before it — which makes
// resuming after an interruption exact.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>

#include "handpose/core/parallel_for.h"
#include "handpose/core/progress.h"
#include "handpose/forest/decision_forest.h"

namespace handpose {

struct ForestTrainingImage {
  cv::Mat depth;  // CV_16UC1 mm, 0 = no reading
  cv::Mat mask;   // CV_8UC1, non-zero = hand
};

struct ForestTrainingOptions {
  int trees = 4;
  int max_height = 25;
  // Random weak learners (offset pair x threshold) scored at every node (the paper: 10,000).
  int candidates = 10000;
  // Hand pixels drawn per image, fewer where an image has fewer.
  int pixels_per_class = 500;
  // Background pixels drawn per image, as a multiple of pixels_per_class. A background sample stands
  // for far more pixels than a hand sample (an image has ~50x more background), so one stray sample
  // can outweigh a leaf's hand pixels; drawing more of them makes each weigh less.
  double background_per_hand = 1;
  // Share of the background pixels drawn near the hand (within near_background_radius_mm of the
  // hand's centre, in the image and in depth): the forearm and what lies just behind the hand are
  // what the forest must learn to reject, and uniform sampling rarely picks them.
  double near_background_share = 0.5;
  double near_background_radius_mm = 300;
  // A node with fewer training pixels becomes a leaf.
  int min_samples = 10;
  std::uint64_t seed = 1;
  FeatureSamplingOptions features;
  // Memory for the candidates' histograms of one pass over the images (about 160 KB a node with the
  // defaults); a level with more open nodes takes more passes. Does not change the forest.
  std::size_t max_histogram_bytes = std::size_t{1} << 30;
  // Images a pass reads together, scoring their pixels node by node (0: all). Only a set paged from
  // disk needs a limit (what fits its memory budget). Does not change the forest.
  std::size_t images_per_chunk = 0;
  ParallelOptions parallel;

  void Check() const;
  // The settings that shape the forest, as JSON (stored in the forest file; a checkpoint resumes only
  // with equal settings).
  nlohmann::json ToJson() const;
};

// Information gain of a split: H(parent) - sum_side n_side / n H(side), over [background, hand] counts.
double InformationGain(const std::array<double, 2>& left, const std::array<double, 2>& right);

// Tree number tree_index (0-based) of a forest trained with options.
DecisionTree TrainDecisionTree(const std::vector<ForestTrainingImage>& images, const ForestTrainingOptions& options,
                               int tree_index);

// Trees [first, end) of a forest trained with options. With a checkpoint path, they are written there
// (atomically, `settings` as the file's metadata, "trees" set to the count written) after every tree,
// and a run that finds a checkpoint with the same settings continues after its trees.
DecisionForest TrainDecisionTrees(const std::vector<ForestTrainingImage>& images, const ForestTrainingOptions& options, int first,
                                  int end, const nlohmann::json& settings, const std::filesystem::path& checkpoint = {},
                                  const ProgressCallback& progress = {});

// The whole forest. With a checkpoint path, the forest is written there (atomically) after every tree,
// and a run that finds a checkpoint trained with the same settings continues from it.
DecisionForest TrainDecisionForest(const std::vector<ForestTrainingImage>& images, const ForestTrainingOptions& options,
                                   const std::filesystem::path& checkpoint = {}, const ProgressCallback& progress = {});

}  // namespace handpose
