// fit-dataset: labels a depth dataset by fitting the hand model to every frame (PrPSO + Nelder-Mead
// against depth rendered with EGL), resumable and shardable.
//   fit-dataset --data DIR --out DIR --init FILE [--cameras 1,2,3] [--model FILE] [--forest forest.bin]
//               [--scale S | --shape shape.json | --no-shape-estimate] [--shard k/N | --merge-shards N] [--seed S]
//               [--report out.json]
// Nothing a real capture lacks is read unless asked for by name: the masks come from the forest (the
// shipped one by default) unless --dataset-masks, and synth's true shapes only with --oracle-shape.
// Each sequence's hand shape is estimated from its frames unless --scale or --shape gives it.
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "common/option_checks.h"
#include "common/output_checks.h"
#include "common/run_tool.h"
#include "common/shard_flags.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/find_model_file.h"
#include "handpose/core/progress.h"
#include "handpose/fit/fit_dataset.h"
#include "handpose/model/hand_shape_file.h"

int main(int argc, char** argv) {
  CLI::App app{"Fits the hand model to every frame of a depth dataset (labels like NYU's).", "fit-dataset"};
  handpose::FitDatasetOptions options;
  std::string data, out, init, model_path, forest_path, shape_path, report_path;
  app.add_option("--data", data, "Dataset folder (depth_<camera>_<frame>.png; mask_<camera>_<frame>.png with --dataset-masks)")->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--out", out, "Output folder (resumable: rerun with the same arguments)")->required();
  app.add_option("--init", init, "Start poses: one line (frame 1) or one per frame")->required()->check(CLI::ExistingFile);
  app.add_option("--cameras", options.cameras, "Cameras to fit against, e.g. 1,2,3")->delimiter(',')
      ->check(handpose::Count(1, 3))
      ->capture_default_str();
  app.add_option("--camera", options.camera, "Camera preset or file when the dataset has no cameras.json")->capture_default_str();
  app.add_option("--model", model_path, "Hand model (default: the project's default hand)")->check(CLI::ExistingFile);
  app.add_option("--forest", forest_path, "Forest that finds the hand masks (default: the shipped forest.bin)")->check(CLI::ExistingFile);
  auto* scale_option = app.add_option("--scale", options.shape.scale,
                                      "The user's hand scale, with the model's own finger lengths (no estimate)")
      ->check(handpose::FiniteRange(0.25, 4))
      ->capture_default_str();
  auto* shape_option = app.add_option("--shape", shape_path,
                                      "The user's hand shape: a JSON file of scale, finger_lengths and thickness_offset_mm (no estimate)")
      ->check(CLI::ExistingFile)
      ->excludes(scale_option);
  bool no_estimate = false;
  auto* no_estimate_option = app.add_flag("--no-shape-estimate", no_estimate,
                                          "Fit with the model's own shape at scale 1 instead of estimating each sequence's")
      ->excludes(scale_option)
      ->excludes(shape_option);
  app.add_option("--calibration-candidates", options.calibration_candidates,
                 "Frames of each sequence fitted before its shape is estimated")
      ->check(handpose::Count(1, handpose::kMaxFrames))
      ->capture_default_str();
  app.add_option("--calibration-frames", options.calibration_frames,
                 "Of those, how many (spread over their poses) the shape is estimated from")
      ->check(handpose::Count(1, 1000))
      ->capture_default_str();
  app.add_option("--calibration-rounds", options.calibration.rounds,
                 "Rounds of a scale search and a pose step before the estimate's shape step")
      ->check(handpose::Count(0, 100))
      ->capture_default_str();
  app.add_option("--scale-search-frames", options.scale_search_frames,
                 "First frames of each sequence fitted at each of a few scales to choose the estimate's scale")
      ->check(handpose::Count(1, handpose::kMaxFrames))
      ->capture_default_str();
  app.add_option("--calibration-evaluations", options.calibration.shape_evaluations,
                 "Shapes each shape step scores")
      ->check(handpose::Count(8, handpose::kMaxSteps))
      ->capture_default_str();
  app.add_flag("--oracle-shape", options.oracle_shape,
               "Fit each user of a synthetic set with its true shape from manifest.json (for comparisons: a real capture has none)")
      ->excludes(scale_option)
      ->excludes(shape_option)
      ->excludes(no_estimate_option);
  app.add_flag("--dataset-masks", options.dataset_masks,
               "Take the hand masks from the dataset's mask files (synth's true masks, or masks of your own) instead of the forest");
  const handpose::ShardOptions shard_options(app, "Fit part k of N of the sequences (k, k + N, ...), as k/N; no summary files",
                                             "Fit nothing: once every frame of all N shards is fitted, write the summary "
                                             "files (same flags otherwise), or name the shards that are not");
  app.add_option("--frames", options.max_frames, "Fit only the first N frames (0: all)")
      ->check(handpose::Count(0, handpose::kMaxFrames))
      ->capture_default_str();
  app.add_option("--generations", options.frame.swarm.max_generations, "PrPSO generations a frame")
      ->check(handpose::Count(1, handpose::kMaxSteps))
      ->capture_default_str();
  app.add_option("--initial-scatter", options.frame.swarm.initial_scatter,
                 "Initial scatter of every swarm around its start, as a fraction of the search radii")
      ->check(handpose::FiniteRange(0, 1, handpose::RangeEnd::kOpen, handpose::RangeEnd::kClosed))
      ->capture_default_str();
  app.add_option("--global-generations", options.frame.global_generations,
                 "Generations of the first swarm over the global pose only (0: none)")
      ->check(handpose::Count(0, handpose::kMaxSteps))
      ->capture_default_str();
  app.add_option("--simplex-evaluations", options.frame.simplex.max_evaluations, "Nelder-Mead budget a frame (0: none)")
      ->check(handpose::Count(0, 100 * handpose::kMaxSteps))
      ->capture_default_str();
  app.add_option("--finger-generations", options.frame.finger_generations,
                 "Generations of each finger's own restart swarm after the polish (0: none)")
      ->check(handpose::Count(0, handpose::kMaxSteps))
      ->capture_default_str();
  app.add_option("--finger-restart-max-hidden", options.finger_restart_max_hidden,
                 "Restart fingers only where at most this share of the start pose's model is hidden behind "
                 "something that is not the hand (1: always)")
      ->check(handpose::FiniteRange(0, 1))
      ->capture_default_str();
  app.add_option("--finger-restart-min-cameras", options.finger_restart_min_cameras,
                 "Restart fingers only where at least this many cameras see the hand")
      ->check(handpose::Count(1, 3))
      ->capture_default_str();
  app.add_option("--finger-swarm", options.frame.finger_swarm_size, "Particles of a finger's restart swarm")
      ->check(handpose::Count(2, handpose::kMaxSteps))
      ->capture_default_str();
  app.add_flag("--finger-pairs", options.frame.finger_pairs,
               "Restart neighbouring fingers two at a time (little + ring, ring + middle, middle + index)");
  app.add_flag("--finger-best-first", options.frame.finger_best_first,
               "Restart every finger from the same pose and keep the one that lowers the objective most, repeatedly");
  app.add_flag("--curl-candidates", options.frame.curl_candidates,
               "Try each finger straight, half curled, curled and in a fist before the full swarm; keep what lowers the objective");
  app.add_option("--curl-refit-generations", options.frame.curl_refit_generations,
                 "After the polish, refine the best curl candidate with a swarm of this many generations and keep it if it ends lower (0: none)")
      ->check(handpose::Count(0, handpose::kMaxSteps))
      ->capture_default_str();
  app.add_option("--curl-refit-margin", options.frame.curl_refit_margin,
                 "Refine the candidate only if its objective is within this fraction of the fit's")
      ->check(handpose::FiniteNonNegative())
      ->capture_default_str();
  app.add_option("--finger-radius", options.frame.finger_radius_fraction,
                 "Radius of a finger's restart swarm, as a fraction of each angle's range")
      ->check(handpose::FinitePositive())
      ->capture_default_str();
  app.add_option("--tile-size", options.objective.tile_size, "Tile edge (pixels) poses are scored at")
      ->check(handpose::Count(8, 512))
      ->capture_default_str();
  app.add_option("--render-threads", options.objective.render_threads,
                 "Threads drawing the poses (0: one a core on a software renderer, one on a GPU)")
      ->check(handpose::Count(0, 8))
      ->capture_default_str();
  app.add_option("--triangles", options.objective.triangles,
                 "Triangles of the mesh drawn into the tiles (0: the model's own)")
      ->check(handpose::Count(0, 10000000))
      ->capture_default_str();
  app.add_option("--single-camera-triangles", options.objective.single_camera_triangles,
                 "The same when one camera is fitted")
      ->check(handpose::Count(0, 10000000))
      ->capture_default_str();
  app.add_option("--clamp-mm", options.objective.clamp_mm, "d_max of the data term (mm)")
      ->check(handpose::FinitePositive())
      ->capture_default_str();
  app.add_option("--temporal-weight", options.objective.temporal_weight,
                 "Weight of T(C): joint angles tied to the previous frame's, per squared tenth of a range (0: off)")
      ->check(handpose::FiniteNonNegative())
      ->capture_default_str();
  app.add_option("--single-view-interpenetration-weight", options.objective.single_view_interpenetration_weight,
                 "Weight of P(C) per mm of overlap when one camera sees the hand")
      ->check(handpose::FiniteNonNegative())
      ->capture_default_str();
  app.add_option("--interpenetration-weight", options.objective.interpenetration_weight,
                 "Weight of P(C) per mm of overlap when two or three cameras see the hand")
      ->check(handpose::FiniteNonNegative())
      ->capture_default_str();
  app.add_flag("--follow-hand", options.follow_hand,
               "Move each frame's start with the hand's observed points since the previous frame");
  app.add_flag("--predict-motion", options.predict_motion,
               "Start each frame from the previous pose moved on by its last step (default: the previous pose)");
  app.add_flag("!--no-motion-guess", options.motion_guess,
               "Do not seed particles with the previous pose moved on by its last step (the swarms stay centred on the previous pose)");
  app.add_option("--seed", options.seed, "Seed")
      ->check(handpose::Seed())
      ->capture_default_str();
  app.add_option("--report", report_path, "Write a JSON summary of this run (a shard's: to REPORT.shard-k-of-N)");
  return handpose::RunTool(app, argc, argv, [&] {
    // --out is a folder of fitted files (joint_data.mat, coefficients.txt: a dataset's names), so it
    // may not be the dataset itself, nor a file given as an input.
    const std::vector<handpose::FlagPath> inputs = {{"--data", data}, {"--init", init}, {"--model", model_path},
                                                    {"--forest", forest_path}, {"--shape", shape_path},
                                                    {"--camera", options.camera}};
    handpose::CheckOutputsAreNotInputs({{"--out", out}}, inputs);
    handpose::CheckOutputs({{"--report", report_path}}, inputs);
    handpose::CheckOutputsAreNotInputs({{"--report", report_path}, {"--out", out}}, {});
    handpose::CheckOutputFolders({{"--out", out}});
    handpose::RemoveDeadWritersTemporariesBeside({{"--report", report_path}});
    options.data = data;
    options.out = out;
    options.init = init;
    const handpose::ShardFlags shard = shard_options.Parse();
    options.shard = shard.shard;
    options.shards = shard.shards;
    options.merge_shards = shard.merge;
    const handpose::HandModel model =
        handpose::LoadHandModel(model_path.empty() ? handpose::DefaultHandModelPath() : std::filesystem::path(model_path));
    if (!shape_path.empty()) options.shape = handpose::ReadHandShapeFile(shape_path);
    options.estimate_shape = shape_path.empty() && scale_option->count() == 0 && !no_estimate;
    handpose::DecisionForest forest;
    if (!options.dataset_masks) {
      forest = handpose::ReadForestFile(handpose::FindModelFile(handpose::kDefaultForestFile, "forest", forest_path));
    }
    handpose::ProgressPrinter progress("fit-dataset", std::cerr, handpose::StandardErrorIsTerminal());
    const handpose::FitDatasetReport report =
        handpose::FitDataset(model, options, options.dataset_masks ? nullptr : &forest, progress.Callback());
    progress.Finish();
    // The shape estimates' time is the frames' too.
    const double seconds = report.seconds + report.calibration_seconds;
    const double per_frame = report.frames_fitted > 0 ? seconds / report.frames_fitted : 0;
    std::printf("%s: %d of %d frames fitted by this run (%d done; %d without a hand), %.2f s a frame "
                "(%d shapes estimated in %.1f s), %.0f poses/s, mean objective %.3f, %d restarts%s\n",
                out.c_str(), report.frames_fitted, report.frames, report.frames_done, report.frames_without_hand, per_frame,
                report.shapes_estimated,
                report.calibration_seconds, report.seconds > 0 ? report.evaluations / report.seconds : 0.0,
                report.mean_objective, report.restarts, report.complete ? "; summary written" : "");
    if (!report_path.empty()) {
      const nlohmann::json json = {{"frames", report.frames},
                                   {"frames_fitted", report.frames_fitted},
                                   {"frames_done", report.frames_done},
                                   {"frames_without_hand", report.frames_without_hand},
                                   {"seconds_per_frame", per_frame},
                                   {"shapes_estimated", report.shapes_estimated},
                                   {"calibration_seconds", report.calibration_seconds},
                                   {"evaluations", report.evaluations},
                                   {"evaluations_per_second", report.seconds > 0 ? report.evaluations / report.seconds : 0.0},
                                   {"mean_objective", report.mean_objective},
                                   {"restarts", report.restarts},
                                   {"complete", report.complete}};
      // Every shard's report is a file of its own: no two tasks of an array job write one file.
      handpose::WriteFileAtomically(shard.covers_all() ? report_path
                                                       : report_path + ".shard-" + std::to_string(shard.shard) + "-of-" +
                                                             std::to_string(shard.shards),
                                    json.dump(2) + "\n");
    }
  });
}
