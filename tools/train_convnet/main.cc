// train-convnet: trains the heat-map ConvNet (paper section 5) on labelled datasets in NYU's layout
// (synth or fit-dataset output), validating after every epoch, checkpointing after every epoch
// (rerun the same command to resume), with optional early stopping, and writes the model, the
// learning curve and a report with the validation set's heat-map accuracy.
//   train-convnet --data DIR [--data DIR ...] --val DIR --out convnet.bin [--arch FILE|paper|paper-head|small]
//                 [--epochs N] [--batch 64] [--seed S] [--patience N] [--checkpoint FILE]
//                 [--optimizer sgd|adam] [--learning-rate L] [--lr-patience N] [--lr-factor F] [--min-learning-rate L]
//                 [--lr-cosine-epochs N] [--lr-step-epochs E1,E2,...] [--lr-step-factor F]
//                 [--report out.json] [--curve FILE.csv] [--curve-plot FILE.png] [--init MODEL]
// --init starts from a trained model's weights (to go on with more data or other settings); its
// architecture must be the one asked for.
#include <chrono>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "common/option_checks.h"
#include "common/output_checks.h"
#include "common/run_tool.h"
#include "handpose/convnet/evaluate_heatmaps.h"
#include "handpose/convnet/load_crop_dataset.h"
#include "handpose/convnet/make_convnet_model.h"
#include "handpose/convnet/train_convnet.h"
#include "handpose/convnet/training_curve.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"

namespace {

// A preset's name (ArchitectureByName), or a JSON file holding an architecture (docs/formats.md).
handpose::NetworkArchitecture LoadArchitecture(const std::string& name_or_path) {
  if (!std::filesystem::is_regular_file(name_or_path)) {
    try {
      return handpose::ArchitectureByName(name_or_path);
    } catch (const handpose::Error&) {
      throw handpose::Error(name_or_path +
                            ": neither an architecture name (paper, paper-head, small, small-head, refiner) nor a file");
    }
  }
  return handpose::ReadNetworkArchitectureFile(name_or_path);
}

std::vector<handpose::CropSample> LoadSamples(const std::vector<std::string>& dirs,
                                              const handpose::PreprocessOptions& preprocessing,
                                              const handpose::CropDatasetOptions& options, const char* what) {
  std::vector<handpose::CropSample> samples;
  for (const std::string& dir : dirs) {
    handpose::ProgressPrinter progress(std::string("reading ") + what + " " + dir, std::cerr,
                                       handpose::StandardErrorIsTerminal());
    handpose::CropDataset dataset = handpose::LoadCropDataset(dir, preprocessing, options, progress.Callback());
    samples.insert(samples.end(), std::make_move_iterator(dataset.samples.begin()),
                   std::make_move_iterator(dataset.samples.end()));
  }
  return samples;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Trains the heat-map ConvNet (checkpoints after every epoch; rerun the same command to resume).",
               "train-convnet"};
  std::vector<std::string> data, validation;
  std::string out, arch_name = "paper", init_path, checkpoint, report_path, curve_path, plot_path, camera_name = "nyu";
  handpose::TrainConvNetOptions options;
  handpose::CropDatasetOptions dataset_options;
  bool no_augment = false, fresh = false, save_every_epoch = false;
  app.add_option("--data", data, "Training dataset folder, NYU layout (repeatable)")->required();
  app.add_option("--val", validation, "Validation dataset folder (repeatable)")->required();
  app.add_option("--out", out, "Model file to write")->required();
  app.add_option("--arch", arch_name, "Architecture: paper, paper-head (the paper's with a convolutional head), small, refiner (the keypoint "
                 "refiner's) or a JSON file")
      ->capture_default_str();
  double crop_side_mm = 0;
  app.add_option("--crop-side", crop_side_mm,
                 "Side of the crop in mm at the centre's depth (0: 300, the paper's; the refiner: 96)")
      ->check(handpose::FiniteNonNegative())->capture_default_str();
  std::string center_name = "hand";
  app.add_option("--center", center_name,
                 "Centre of the crops: hand (the ConvNet's) or keypoint (one drawn per view, the refiner's)")
      ->check(CLI::IsMember({"hand", "keypoint"}))->capture_default_str();
  app.add_option("--crops-per-view", dataset_options.crops_per_view,
                 "With --center keypoint: crops a view, each centred on another keypoint")
      ->check(handpose::Count(1, 1000))
      ->capture_default_str();
  app.add_option("--max-shift", options.augmentation.max_shift_px,
                 "Augmentation: largest random shift of a crop, crop pixels each axis")
      ->check(handpose::FiniteNonNegative())->capture_default_str();
  app.add_option("--dropout", options.dropout,
                 "Dropout rate on the hidden fully connected activations while training, in [0, 1)")
      ->check(handpose::FiniteRange(0, 0.99))->capture_default_str();
  app.add_option("--init", init_path,
                 "Start from this model's weights (same architecture); a checkpoint, if any, still wins");
  app.add_option("--epochs", options.epochs, "Epochs at most")
      ->check(handpose::Count(1, handpose::kMaxSteps))
      ->capture_default_str();
  app.add_option("--batch", options.batch, "Batch size")
      ->check(handpose::Count(1, 10000))
      ->capture_default_str();
  app.add_option("--seed", options.seed, "Seed of the weights, shuffles and augmentation")
      ->check(handpose::Seed())
      ->capture_default_str();
  std::string optimizer_name = "sgd";
  app.add_option("--optimizer", optimizer_name, "sgd (the paper's SGD with momentum) or adam")
      ->check(CLI::IsMember({"sgd", "adam"}))
      ->capture_default_str();
  double learning_rate = 0;
  app.add_option("--learning-rate", learning_rate, "First epoch's step size (0: the optimiser's default, SGD 0.2, Adam 0.0001)")
      ->check(handpose::FiniteNonNegative())
      ->capture_default_str();
  app.add_option("--lr-patience", options.learning_rate_schedule.patience,
                 "Lower the rate after this many epochs without a lower validation loss (0: constant rate)")
      ->check(handpose::Count(0, handpose::kMaxSteps))
      ->capture_default_str();
  app.add_option("--lr-factor", options.learning_rate_schedule.factor, "Multiplier of the rate at each drop")
      ->check(handpose::FiniteRange(0, 1, handpose::RangeEnd::kOpen, handpose::RangeEnd::kOpen))
      ->capture_default_str();
  app.add_option("--min-learning-rate", options.learning_rate_schedule.min_learning_rate,
                 "The rate never drops below this; with --lr-cosine-epochs, the rate of the last epochs")
      ->check(handpose::FiniteNonNegative())
      ->capture_default_str();
  app.add_option("--lr-cosine-epochs", options.learning_rate_schedule.cosine_epochs,
                 "Lower the rate along half a cosine to --min-learning-rate over this many epochs (0: off; "
                 "not with --lr-patience)")
      ->check(handpose::Count(0, handpose::kMaxSteps))
      ->capture_default_str();
  app.add_option("--lr-step-epochs", options.learning_rate_schedule.step_epochs,
                 "Multiply the rate by --lr-step-factor after each of these epochs, e.g. 36,44 (with a constant "
                 "rate or --lr-patience, not with --lr-cosine-epochs)")
      ->delimiter(',')
      ->check(handpose::Count(1, handpose::kMaxSteps));
  app.add_option("--lr-step-factor", options.learning_rate_schedule.step_factor, "Multiplier of the rate at each step")
      ->check(handpose::FiniteRange(0, 1, handpose::RangeEnd::kOpen, handpose::RangeEnd::kOpen))
      ->capture_default_str();
  app.add_option("--momentum", options.sgd.momentum, "SGD momentum")
      ->check(handpose::FiniteRange(0, 1, handpose::RangeEnd::kClosed, handpose::RangeEnd::kOpen))
      ->capture_default_str();
  app.add_option("--weight-decay", options.sgd.weight_decay, "L2 factor on the weights (SGD and Adam)")
      ->check(handpose::FiniteNonNegative())
      ->capture_default_str();
  app.add_option("--patience", options.early_stopping_patience,
                 "Stop after this many epochs without a lower validation loss (0: never)")
      ->check(handpose::Count(0, handpose::kMaxSteps))
      ->capture_default_str();
  app.add_flag("--no-augment", no_augment, "Train on the crops as they are (no random rotation, scale, shift)");
  app.add_option("--heatmap-sigma", options.heatmap_sigma, "Deviation of the target Gaussians, heat-map pixels")
      ->check(handpose::FinitePositive())
      ->capture_default_str();
  app.add_option("--camera", camera_name, "Camera preset (nyu, sr305) or camera file of the datasets")
      ->capture_default_str();
  app.add_option("--cameras", dataset_options.cameras, "Camera views to use, 1-based (default: all)")
      ->check(handpose::Count(1, handpose::kMaxCamera));
  app.add_option("--checkpoint", checkpoint, "Checkpoint file (default: OUT.ckpt)");
  app.add_flag("--fresh", fresh, "Ignore (overwrite) an existing checkpoint");
  app.add_option("--threads", options.parallel.num_threads, "Threads (0: all cores)")
      ->check(handpose::Count(0, handpose::kMaxThreads))
      ->capture_default_str();
  app.add_option("--report", report_path, "Write a JSON report (epochs, validation accuracy)");
  app.add_option("--curve", curve_path, "Write the learning curve as CSV");
  app.add_option("--curve-plot", plot_path, "Write the learning curve as a PNG plot");
  app.add_flag("--save-every-epoch", save_every_epoch,
               "Also write OUT (and the curve files) after every epoch, with the weights the run would end with "
               "then, to evaluate a long run while it goes on");
  return handpose::RunTool(app, argc, argv, [&] {
    const auto start = std::chrono::steady_clock::now();
    options.augment = !no_augment;
    options.optimizer = optimizer_name == "adam" ? handpose::ConvNetOptimizer::kAdam : handpose::ConvNetOptimizer::kSgdMomentum;
    options.adam.weight_decay = options.sgd.weight_decay;
    if (learning_rate > 0) options.sgd.learning_rate = options.adam.learning_rate = learning_rate;
    options.checkpoint = checkpoint.empty() ? out + ".ckpt" : checkpoint;
    // Outputs that cannot be written, or that are inputs, are found before the training, not after it.
    std::vector<handpose::FlagPath> inputs = {{"--init", init_path}, {"--camera", camera_name}, {"--arch", arch_name}};
    for (const std::string& dir : data) inputs.push_back({"--data", dir});
    for (const std::string& dir : validation) inputs.push_back({"--val", dir});
    handpose::CheckOutputs({{"--out", out}, {"--checkpoint", options.checkpoint}, {"--report", report_path},
                            {"--curve", curve_path}, {"--curve-plot", plot_path}},
                           inputs);
    options.Check();  // before minutes of reading the data
    handpose::RemoveDeadWritersTemporariesBeside({{"--out", out}, {"--checkpoint", options.checkpoint}, {"--report", report_path},
                                                  {"--curve", curve_path}, {"--curve-plot", plot_path}});
    if (fresh) std::filesystem::remove(options.checkpoint);
    dataset_options.camera = handpose::LoadCamera(camera_name).intrinsics;
    dataset_options.parallel = options.parallel;
    dataset_options.center = center_name == "keypoint" ? handpose::CropCenter::kOneKeypoint : handpose::CropCenter::kHand;
    dataset_options.center_seed = options.seed;
    handpose::ConvNetModel model = handpose::MakeUntrainedConvNetModel(
        LoadArchitecture(arch_name), static_cast<int>(dataset_options.keypoints.size()));
    if (crop_side_mm > 0) model.preprocessing.crop_side_mm = crop_side_mm;
    model.preprocessing.Check();
    if (!init_path.empty()) {
      handpose::ConvNetModel initial = handpose::ReadConvNetFile(init_path);
      if (initial.architecture.ToJson() != model.architecture.ToJson()) {
        handpose::ThrowFileError(init_path, "its architecture is not the one asked for (--arch " + arch_name + ")");
      }
      if (crop_side_mm > 0 && initial.preprocessing.crop_side_mm != crop_side_mm) {
        handpose::ThrowFileError(init_path, "its crops are " + std::to_string(initial.preprocessing.crop_side_mm) +
                                                " mm, not the --crop-side asked for");
      }
      model.preprocessing = initial.preprocessing;
      model.parameters = std::move(initial.parameters);
    }
    const std::vector<handpose::CropSample> training =
        LoadSamples(data, model.preprocessing, dataset_options, "training");
    std::vector<handpose::CropDataset> held_out;
    std::vector<handpose::CropSample> validation_samples;
    for (const std::string& dir : validation) {
      held_out.push_back(handpose::LoadCropDataset(dir, model.preprocessing, dataset_options));
      validation_samples.insert(validation_samples.end(), held_out.back().samples.begin(),
                                held_out.back().samples.end());
    }
    const bool resuming = std::filesystem::exists(options.checkpoint);
    std::printf("training on %zu crops, validating on %zu%s\n", training.size(), validation_samples.size(),
                resuming ? (" (resuming from " + options.checkpoint.string() + ")").c_str() : "");
    std::fflush(stdout);
    std::vector<handpose::EpochReport> reports;
    {
      handpose::ProgressPrinter progress("training", std::cerr, handpose::StandardErrorIsTerminal());
      // Each epoch's line as it ends (stdout may be a file that a user follows), and the files so far.
      const auto on_epoch = [&](const std::vector<handpose::EpochReport>& so_far,
                                const handpose::NetworkParameters<float>& final_weights) {
        const handpose::EpochReport& r = so_far.back();
        std::printf("epoch %3d: training MSE %.6f, validation MSE %.6f, rate %g\n", r.epoch, r.training_loss,
                    r.validation_loss, r.learning_rate);
        std::fflush(stdout);
        if (!save_every_epoch) return;
        handpose::ConvNetModel snapshot{model.architecture, model.preprocessing, final_weights, options.ToJson()};
        snapshot.training["reports"] = handpose::ReportsToJson(so_far);
        snapshot.training["best_epoch"] = handpose::BestEpoch(so_far);
        handpose::WriteConvNetFile(out, snapshot);
        if (!curve_path.empty()) handpose::WriteTrainingCurveCsv(curve_path, so_far);
        if (!plot_path.empty()) handpose::WriteTrainingCurvePlot(plot_path, so_far);
      };
      reports = handpose::TrainConvNet(model, training, validation_samples, options, progress.Callback(), on_epoch);
    }
    if (!init_path.empty()) model.training["initialised_from"] = init_path;
    handpose::WriteConvNetFile(out, model);
    const int best = model.training.at("best_epoch").get<int>();
    std::printf("best epoch %d%s; wrote %s\n", best,
                model.training.at("stopped_early").get<bool>() ? " (stopped early)" : "", out.c_str());
    if (!curve_path.empty()) handpose::WriteTrainingCurveCsv(curve_path, reports);
    if (!plot_path.empty()) handpose::WriteTrainingCurvePlot(plot_path, reports);
    nlohmann::json report = {{"model", out},
                             {"training_samples", training.size()},
                             {"validation_samples", validation_samples.size()},
                             {"options", options.ToJson()},
                             {"reports", model.training.at("reports")},
                             {"best_epoch", best},
                             {"stopped_early", model.training.at("stopped_early")},
                             {"resumed", resuming}};
    nlohmann::json accuracy = nlohmann::json::array();
    for (const handpose::CropDataset& dataset : held_out) {
      const handpose::HeatmapEvaluation evaluation = handpose::EvaluateHeatmaps(model, dataset);
      std::printf("%s: mean heat-map UV error %.3f px (%dx%d), %.2f px in the image\n",
                  dataset.directory.string().c_str(), evaluation.all.mean_uv_error_px, evaluation.heatmap_size,
                  evaluation.heatmap_size, evaluation.all.mean_image_error_px);
      nlohmann::json json = evaluation.ToJson();
      json.erase("view_errors_px");
      json.erase("view_keypoint_errors_px");
      json.erase("view_palm_facing");
      json["data"] = dataset.directory.string();
      accuracy.push_back(json);
    }
    report["validation"] = accuracy;
    report["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!report_path.empty()) handpose::WriteFileAtomically(report_path, report.dump(2) + "\n");
  });
}
