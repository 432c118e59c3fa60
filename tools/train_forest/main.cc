// train-forest: trains the per-pixel hand/background forest on segmentation datasets (synth's
// layout), checkpointing after every tree (rerun the same command to resume), and reports the
// validation error per tree count.
//   train-forest --data DIR [--data DIR ...] --out forest.bin [--trees 4] [--height 25]
//                [--candidates 10000] [--pixels-per-image N] [--validation DIR] [--seed S] [--report out.json]
//                [--memory-budget-mb MB] [--cache-dir DIR] [--shard k/N | --merge-shards N]
// A training set larger than the memory budget is paged from a cache file (forest_training_set.h).
// A shard trains its block of the trees into <out>.shard-k-of-N; the merge joins them into --out and
// then validates (forest_shards.h).
#include <cmath>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "common/option_checks.h"
#include "common/output_checks.h"
#include "common/run_tool.h"
#include "common/shard_flags.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/forest/forest_shards.h"
#include "handpose/forest/forest_training_set.h"
#include "handpose/forest/learning_curve.h"

int main(int argc, char** argv) {
  CLI::App app{"Trains the hand/background decision forest (checkpoints after every tree; rerun to resume, or with more --trees to add trees).", "train-forest"};
  std::vector<std::string> data, validation;
  std::string out, report_path;
  handpose::ForestTrainingOptions options;
  int pixels_per_image = 1000;
  auto* data_option = app.add_option("--data", data, "Training dataset folder (repeatable; not read by --merge-shards)")
                          ->check(CLI::ExistingDirectory);
  app.add_option("--out", out, "Forest file (also the checkpoint)")->required();
  app.add_option("--trees", options.trees, "Trees")
      ->check(handpose::Count(1, 1000))
      ->capture_default_str();
  app.add_option("--height", options.max_height, "Largest tree height")
      ->check(handpose::Count(1, 60))
      ->capture_default_str();
  app.add_option("--candidates", options.candidates, "Random features scored at every node")
      ->check(handpose::Count(1, 1000000))
      ->capture_default_str();
  app.add_option("--pixels-per-image", pixels_per_image,
                 "Training pixels drawn per image at --background-per-hand 1 (half hand, half background)")
      ->check(handpose::Count(2, 1000000))
      ->capture_default_str();
  app.add_option("--background-per-hand", options.background_per_hand, "Background pixels drawn per hand pixel")
      ->check(handpose::FiniteRange(0, 100, handpose::RangeEnd::kOpen, handpose::RangeEnd::kClosed))
      ->capture_default_str();
  app.add_option("--min-samples", options.min_samples, "A node with fewer training pixels becomes a leaf")
      ->check(handpose::Count(2, 1000000))
      ->capture_default_str();
  app.add_option("--near-background-share", options.near_background_share,
                 "Share of the background pixels drawn near the hand")
      ->check(handpose::FiniteRange(0, 1))
      ->capture_default_str();
  app.add_option("--two-offset-share", options.features.two_offset_share,
                 "Share of two-offset features (the rest: depth differences)")
      ->check(handpose::FiniteRange(0, 1))
      ->capture_default_str();
  app.add_option("--min-offset", options.features.min_offset, "Smallest feature offset (pixel * mm)")
      ->check(handpose::FinitePositive())
      ->capture_default_str();
  app.add_option("--max-offset", options.features.max_offset, "Largest feature offset (pixel * mm)")
      ->check(handpose::FinitePositive())
      ->capture_default_str();
  app.add_option("--min-threshold", options.features.min_threshold, "Smallest non-zero feature threshold (mm)")
      ->check(handpose::FinitePositive())
      ->capture_default_str();
  app.add_option("--max-threshold", options.features.max_threshold, "Largest feature threshold (mm)")
      ->check(handpose::FinitePositive())
      ->capture_default_str();
  app.add_option("--validation", validation, "Validation dataset folder (repeatable)")->check(CLI::ExistingDirectory);
  app.add_option("--seed", options.seed, "Seed")
      ->check(handpose::Seed())
      ->capture_default_str();
  app.add_option("--report", report_path, "Write the validation error per tree count and height as JSON");
  double memory_budget_mb = 0;
  std::string cache_dir;
  app.add_option("--memory-budget-mb", memory_budget_mb,
                 "Images larger than this (MB, 3 bytes a pixel) are paged from a cache file, not loaded (0: half the RAM)")
      ->capture_default_str()
      ->check(handpose::FiniteRange(0, 1e9));
  app.add_option("--cache-dir", cache_dir, "Folder of that cache file, on a disk (default: the folder of --out)");
  std::string curve_path, plot_path;
  app.add_option("--curve", curve_path, "Write the learning curve (trees x height) as CSV (needs --validation)");
  app.add_option("--curve-plot", plot_path, "Write the learning curve as a PNG plot (needs --validation)");
  const handpose::ShardOptions shard_options(
      app, "Train part k of N of the trees (a contiguous block) into <out>.shard-k-of-N, as k/N; no validation",
      "Join the N shards' files into --out (same flags otherwise), then validate");
  return handpose::RunTool(app, argc, argv, [&] {
    const handpose::ShardFlags shard = shard_options.Parse();
    if (!shard.merge && data_option->count() == 0) throw handpose::Error("--data is required (but with --merge-shards)");
    // --out is also the checkpoint, read back on a rerun: an existing file there is resumed, not an input.
    std::vector<handpose::FlagPath> inputs;
    for (const std::string& dir : data) inputs.push_back({"--data", dir});
    for (const std::string& dir : validation) inputs.push_back({"--validation", dir});
    handpose::CheckOutputs({{"--out", out}, {"--report", report_path}, {"--curve", curve_path}, {"--curve-plot", plot_path}},
                           inputs);
    handpose::RemoveDeadWritersTemporariesBeside({{"--out", out}, {"--report", report_path}, {"--curve", curve_path},
                                                  {"--curve-plot", plot_path}});
    options.pixels_per_class = std::max(1, pixels_per_image / 2);
    handpose::ForestTrainingSetOptions set_options;
    set_options.memory_budget_bytes =
        memory_budget_mb == 0 ? 0 : std::max<std::int64_t>(1, std::llround(memory_budget_mb * 1e6));
    const std::filesystem::path out_folder = std::filesystem::absolute(out).parent_path();
    set_options.cache_directory = cache_dir.empty() ? out_folder : std::filesystem::path(cache_dir);
    const std::vector<std::filesystem::path> folders(data.begin(), data.end());
    handpose::DecisionForest forest;
    std::size_t training_images = 0;
    if (shard.merge) {
      handpose::MergedForest merged = handpose::MergeForestShards(out, options, shard.shards);
      forest = std::move(merged.forest);
      training_images = merged.training_images;
      handpose::WriteForestFile(out, forest, options.ToJson());
      std::printf("%s: %zu trees joined from %d shards\n", out.c_str(), forest.trees().size(), shard.shards);
    } else {  // the training images are let go before the validation images are loaded
      const handpose::ForestTrainingSet training_set = handpose::ForestTrainingSet::Load(folders, set_options);
      training_images = training_set.images().size();
      std::printf("training on %zu images (%.0f MB, %s)\n", training_images, training_set.raw_bytes() / 1e6,
                  training_set.is_mapped() ? ("paged from a cache file in " + set_options.cache_directory.string()).c_str()
                                           : "held in memory");
      handpose::ProgressPrinter progress("training trees", std::cerr, handpose::StandardErrorIsTerminal());
      if (shard.covers_all()) {
        forest = handpose::TrainDecisionForest(training_set.images(), training_set.FitToMemoryBudget(options), out,
                                               progress.Callback());
      } else {
        const handpose::ForestShard part{shard.shard, shard.shards};
        forest = handpose::TrainForestShard(training_set.images(), training_set.FitToMemoryBudget(options), part, out,
                                            progress.Callback());
      }
      progress.Finish();
    }
    if (!shard.covers_all()) {
      const handpose::TreeRange range = handpose::ForestShardTrees(options.trees, {shard.shard, shard.shards});
      std::printf("%s: shard %d/%d, trees %d-%d of %d trained; join the shards with --merge-shards %d\n",
                  handpose::ForestShardPath(out, {shard.shard, shard.shards}).c_str(), shard.shard, shard.shards,
                  range.first + 1, range.end, options.trees, shard.shards);
      return;
    }
    nlohmann::json report = {{"trees", forest.trees().size()}, {"training_images", training_images}};
    if (!validation.empty()) {
      const handpose::ForestTrainingSet validation_set =
          handpose::ForestTrainingSet::Load({validation.begin(), validation.end()}, set_options);
      const std::vector<handpose::ForestTrainingImage>& held_out = validation_set.images();
      // The learning report (the paper's Figure 10): every tree count at every height.
      const std::vector<handpose::LearningCurvePoint> curve =
          handpose::MeasureLearningCurve(forest, held_out, {5, 10, 15, 20, 25, 30});
      nlohmann::json per_tree_count = nlohmann::json::array();
      for (const handpose::LearningCurvePoint& p : curve) {
        if (p.height != curve.back().height) continue;
        std::printf("%d trees: error ratio %.4f (false positives %.1f %%, false negatives %.1f %%)\n", p.trees, p.error_ratio,
                    100 * p.false_positive_share, 100 * p.false_negative_share);
        per_tree_count.push_back({{"trees", p.trees}, {"error_ratio", p.error_ratio},
                                  {"false_positive_share", p.false_positive_share},
                                  {"false_negative_share", p.false_negative_share}});
      }
      report["validation"] = per_tree_count;
      report["learning_curve"] = handpose::LearningCurveToJson(curve);
      if (!curve_path.empty()) handpose::WriteLearningCurveCsv(curve_path, curve);
      if (!plot_path.empty()) handpose::WriteLearningCurvePlot(plot_path, curve);
    }
    if (!report_path.empty()) handpose::WriteFileAtomically(report_path, report.dump(2) + "\n");
  });
}
