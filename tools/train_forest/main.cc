// train-forest: trains the per-pixel hand/background forest on segmentation datasets (synth's
// layout), checkpointing after every tree (rerun the same command to resume), and reports the
// validation error per tree count.
//   train-forest --data DIR [--data DIR ...] --out forest.bin [--trees 4] [--height 25]
//                [--candidates 10000] [--pixels-per-image N] [--validation DIR] [--seed S] [--report out.json]
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "common/run_tool.h"
#include "handpose/core/file_io.h"
#include "handpose/forest/segmentation_dataset.h"

int main(int argc, char** argv) {
  CLI::App app{"Trains the hand/background decision forest (checkpoints after every tree; rerun to resume).", "train-forest"};
  std::vector<std::string> data, validation;
  std::string out, report_path;
  handpose::ForestTrainingOptions options;
  int pixels_per_image = 1000;
  app.add_option("--data", data, "Training dataset folder (repeatable)")->required()->check(CLI::ExistingDirectory);
  app.add_option("--out", out, "Forest file (also the checkpoint)")->required();
  app.add_option("--trees", options.trees, "Trees")->capture_default_str();
  app.add_option("--height", options.max_height, "Largest tree height")->capture_default_str();
  app.add_option("--candidates", options.candidates, "Random features scored at every node")->capture_default_str();
  app.add_option("--pixels-per-image", pixels_per_image, "Training pixels drawn per image (half hand, half background)")
      ->capture_default_str();
  app.add_option("--validation", validation, "Validation dataset folder (repeatable)")->check(CLI::ExistingDirectory);
  app.add_option("--seed", options.seed, "Seed")->capture_default_str();
  app.add_option("--report", report_path, "Write the validation error per tree count as JSON");
  return handpose::RunTool(app, argc, argv, [&] {
    options.pixels_per_class = std::max(1, pixels_per_image / 2);
    std::vector<handpose::ForestTrainingImage> images;
    for (const std::string& dir : data) {
      auto loaded = handpose::LoadSegmentationDataset(dir);
      images.insert(images.end(), std::make_move_iterator(loaded.begin()), std::make_move_iterator(loaded.end()));
    }
    std::printf("training on %zu images\n", images.size());
    handpose::ProgressPrinter progress("training trees", std::cerr, handpose::StandardErrorIsTerminal());
    const handpose::DecisionForest forest = handpose::TrainDecisionForest(images, options, out, progress.Callback());
    progress.Finish();
    nlohmann::json report = {{"trees", forest.trees().size()}, {"training_images", images.size()}};
    if (!validation.empty()) {
      std::vector<handpose::ForestTrainingImage> held_out;
      for (const std::string& dir : validation) {
        auto loaded = handpose::LoadSegmentationDataset(dir);
        held_out.insert(held_out.end(), std::make_move_iterator(loaded.begin()), std::make_move_iterator(loaded.end()));
      }
      nlohmann::json per_tree_count = nlohmann::json::array();
      for (std::size_t t = 1; t <= forest.trees().size(); ++t) {
        const handpose::DecisionForest first(std::vector<handpose::DecisionTree>(forest.trees().begin(), forest.trees().begin() + static_cast<std::ptrdiff_t>(t)));
        handpose::SegmentationErrors errors;
        for (const auto& image : held_out) {
          const cv::Mat predicted = first.HandProbability(image.depth) > 0.5;
          errors.Add(handpose::CompareMasks(predicted, image.mask, image.depth));
        }
        std::printf("%zu trees: error ratio %.4f (false positives %.1f %%, false negatives %.1f %%)\n", t, errors.ErrorRatio(),
                    100 * errors.FalsePositiveShare(), 100 * errors.FalseNegativeShare());
        per_tree_count.push_back({{"trees", t}, {"error_ratio", errors.ErrorRatio()},
                                  {"false_positive_share", errors.FalsePositiveShare()},
                                  {"false_negative_share", errors.FalseNegativeShare()}});
      }
      report["validation"] = per_tree_count;
    }
    if (!report_path.empty()) handpose::WriteFileAtomically(report_path, report.dump(2) + "\n");
  });
}
