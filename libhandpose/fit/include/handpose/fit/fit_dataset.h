// Labels a depth dataset by model fitting (paper section 4), the way the NYU labels were made: every
// sequence is fitted frame by frame, frame t starting from frame t-1's result (the first from an
// initial pose, which the paper posed by hand; with predict_motion, from t-1 moved on by its last
// step), by FitFrame (PrPSO, then Nelder-Mead) against 1-3 cameras. A frame in which no camera sees
// the hand (all masks empty: it left the view, or the forest missed it) keeps the previous frame's
// pose (its sequence's start pose in a first frame), unfitted and marked, and the sequence goes on
// from it. A frame whose objective jumps (fast motion, a dropped frame) is fitted again from a wider
// swarm, and the better result is kept. Where the hand is seen (little of the start pose hidden
// behind something else, hand_visibility.h), every finger also gets a restart of its own, which
// brings back fingers the sequence lost while the forearm hid them or drifted off slowly.
//
// The user's hand shape: each sequence's shape is estimated from its frames unless one is given
// (estimate_shape): its first frames are fitted from the start pose at a few scales and the best
// scale kept (scale_search), its first calibration_candidates frames fitted with it, the shape
// calibrated on calibration_frames of them that spread over their poses, jointly with their poses
// (calibrate_hand_shape.h), and the sequence is then fitted with it from its first frame.
//
// Layout (docs/formats.md "Fitted dataset"): every finished frame is written at once and atomically,
// as fit/frame_<frame:07d>.json (coefficients, objective terms, time) and synthdepth_<camera>_<frame>.png
// per camera (the fitted model's depth, as NYU's synthdepth); a run that finds those files continues
// after the last finished frame of each sequence. An estimated shape is written as
// fit/shape_<first frame:07d>.json (a hand shape file) before the sequence's first frame, and read
// back on a resume. When every frame is done, coefficients.txt,
// joint_data.mat (the 36 keypoints in every camera, NYU's layout) and fit_report.json are written.
// Sharding: sequences are dealt round-robin to N shards, which write into one folder (every file
// of its own, atomically); every frame's random stream derives from (seed, frame), so shards give
// exactly the frames one run gives. The summary files are written by a run that covers every
// sequence: one without shards, or the merge (merge_shards), which fits nothing, and refuses, naming
// the shards, while frames are missing (docs/cluster.md runs it as a cluster's dependent job).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "handpose/core/progress.h"
#include "handpose/fit/calibrate_hand_shape.h"
#include "handpose/fit/fit_frame.h"
#include "handpose/fit/fit_objective.h"
#include "handpose/forest/clean_hand_mask.h"
#include "handpose/forest/decision_forest.h"
#include "handpose/model/hand_model.h"
#include "handpose/model/hand_shape.h"

namespace handpose {

// The frame options of a sequence fit: FitFrameOptions' with finger restarts of 5 generations.
FitFrameOptions SequenceFrameOptions();

struct FitDatasetOptions {
  std::filesystem::path data;
  std::filesystem::path out;
  // Start poses (a coefficient file): one line = frame 1's; one line per frame = each sequence's
  // first frame takes its own line. Empty: the dataset's own coefficients.txt is not used, so this is
  // required.
  std::filesystem::path init;
  // Cameras to fit against (1-based); cameras.json in the data folder places cameras 2 and 3.
  std::vector<int> cameras = {1};
  // The camera (intrinsics) when the dataset has no cameras.json: a preset name or a camera file.
  std::string camera = "nyu";
  // The hand shape every sequence is fitted with (scale, finger lengths, thickness; the per-user model
  // the paper calibrated by hand), or with estimate_shape the start of each sequence's estimate.
  // Default: the model's own at scale 1.
  HandShape shape;
  // Estimate each sequence's shape from its frames (above), starting from `shape`; off: fit with
  // `shape` as it is (fit-dataset --shape, --scale).
  bool estimate_shape = true;
  // The estimate's start scale: the first scale_search_frames frames fitted from the start pose at
  // the start's scale times each of these (increasing, evenly spaced), the lowest sum of F refined
  // by a parabola through its neighbours (empty: the start's). Poses fitted with one scale favour
  // it, so the calibration's rounds move a scale little (docs/results.md, "Model fitting"): fits
  // that start from the same pose at every scale decide it.
  std::vector<double> scale_search = {0.88, 0.94, 1.0, 1.06, 1.12};
  int scale_search_frames = 3;
  // Frames fitted with the start shape before the estimate, and how many of them it is made from.
  int calibration_candidates = 6;
  int calibration_frames = 4;
  // The estimate (the pose step's seed is derived from seed and the sequence).
  HandShapeCalibrationOptions calibration;
  // Fit each user of synth's manifest.json with that user's true shape instead (no estimate): the
  // synthetic set's truth, which a real capture does not have, so only for comparisons
  // (fit-dataset --oracle-shape).
  bool oracle_shape = false;
  // Shard k of n (1-based): sequences k, k + n, ...; no summary files unless n is 1.
  int shard = 1;
  int shards = 1;
  // Fit nothing: write the summary files once all `shards` shards' frames are there, or throw naming
  // the shards that are not finished (fit-dataset --merge-shards).
  bool merge_shards = false;
  // Last frame to fit (0: all), for trying settings on the start of a dataset.
  int max_frames = 0;
  std::uint64_t seed = 1;
  // Start frame t from frame t-1's pose plus its step from frame t-2 (constant velocity) rather than
  // from frame t-1's pose (the paper). Off by default: on a synthetic sequence it compounded errors
  // (15 frames: 157 mm mean keypoint error with it, 10.8 mm without; docs/results.md, "Model fitting").
  bool predict_motion = false;
  // Seed particles of every swarm with that constant-velocity guess (FitFrame's other_guesses) while
  // the swarms stay centred on frame t-1's pose: a finger moving steadily is searched where it is
  // going, and a wrong guess costs a few particles instead of compounding as predict_motion did. On
  // by default: it lowered the error in all four paired runs on the tuning sequences (2 sequences x
  // 2 seeds, 0.3-0.6 mm) and the held-out mean (3.96 -> 3.66 mm), though not every held-out pair
  // (docs/results.md, "Model fitting").
  bool motion_guess = true;
  // Move the start's position by the shift of the hand's observed points since the previous frame
  // (hand_points_center.h), so the swarm searches around where the hand is, not where it was. Off by
  // default: on two synthetic sequences it helped one and hurt the other with one camera (13.8 -> 10.8
  // mm, 8.9 -> 11.1 mm) and changed little with three (docs/results.md, "Model fitting").
  bool follow_hand = false;
  // Refit a frame whose objective exceeds restart_ratio x the previous frame's (0: never), with the
  // search radii and generations scaled by restart_widening.
  double restart_ratio = 1.6;
  double restart_widening = 2.0;
  // Finger restarts (frame.finger_generations) only in frames where at most this share of the start
  // pose's model, drawn in every camera's depth of the frame, lies hidden behind something that is
  // not the hand (hand_visibility.h); 1: in every frame. Where the forearm hides much of the hand,
  // a wide finger search lowers F by tucking fingers in behind it, and the sequence does not recover.
  double finger_restart_max_hidden = 0.2;
  // ... and only where at least this many cameras see the hand: from one view a finger behind the
  // palm is as free as one behind the forearm (one camera, held out: frames over 10 mm 2.3 % with
  // them against 0.6 % without; docs/results.md, "Model fitting").
  int finger_restart_min_cameras = 2;
  // How far (mm) an observed reading must lie in front of the model to hide it.
  double occlusion_mm = 20;
  // FitFrameOptions' defaults, with finger restarts of 5 generations (where the hand is seen, above):
  // on the tuning sequences they lowered the 3-camera error from 3.48 to 2.85 mm (1,000-triangle
  // tiles; docs/results.md, "Model fitting").
  FitFrameOptions frame = SequenceFrameOptions();
  FitObjectiveOptions objective;
  // Hand masks from the dataset's mask files (synth's true masks, or masks made for a capture) rather
  // than from the forest, which FitDataset then needs.
  bool dataset_masks = false;
  // The forest's masks.
  HandMaskOptions mask;
  ForestInferenceOptions forest_inference;

  void Check() const;
};

struct FitDatasetReport {
  int frames = 0;           // in the dataset (or max_frames)
  int frames_fitted = 0;    // by this run
  int frames_done = 0;      // finished, by this or earlier runs or other shards
  int frames_without_hand = 0;  // of this run's: no camera saw the hand, so the start pose was kept
  int restarts = 0;
  double seconds = 0;       // fitting time of this run's frames
  double calibration_seconds = 0;  // this run's shape estimates, fitting their first frames included
  int shapes_estimated = 0;
  std::int64_t evaluations = 0;
  double mean_objective = 0;  // over the frames of this run that show the hand
  bool complete = false;      // the summary files were written
};

// forest finds the hand masks; it may be null with dataset_masks. The shapes the sequences were fitted
// with go into fit_report.json.
FitDatasetReport FitDataset(const HandModel& model, const FitDatasetOptions& options, const DecisionForest* forest = nullptr,
                            const ProgressCallback& progress = {});

}  // namespace handpose
