#include "handpose/fit/fit_dataset.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "handpose/core/camera_file.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/json_error_text.h"
#include "handpose/core/nyu_joints.h"
#include "handpose/core/nyu_mat_files.h"
#include "handpose/core/png_io.h"
#include "handpose/core/point_cloud.h"
#include "handpose/core/random.h"
#include "handpose/fit/calibrate_hand_shape.h"
#include "handpose/fit/hand_points_center.h"
#include "handpose/fit/hand_visibility.h"
#include "handpose/model/dataset_users.h"
#include "handpose/model/hand_shape_file.h"
#include "handpose/model/pose_file.h"
#include "handpose/optim/parabola_vertex.h"

namespace handpose {
namespace {

// A run of frames fitted one from the next, and the user (hand shape) it shows.
struct Sequence {
  int first = 1, last = 1;  // 1-based, inclusive
  HandShape shape;
};

std::filesystem::path FrameResultPath(const std::filesystem::path& out, int frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%07d.json", frame);
  return out / "fit" / name;
}

nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) ThrowFileError(path, "cannot be read");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    ThrowFileError(path, std::string("is not valid JSON: ") + JsonErrorText(e));
  }
}

// The pose (and F, when total is given) of a finished frame's file, read as json from path.
PoseCoefficients FramePose(const nlohmann::json& json, const std::filesystem::path& path, double* total) {
  PoseCoefficients pose;
  try {
    const auto& values = json.at("coefficients");
    if (values.size() != kPoseCoefficientCount) ThrowFileError(path, "holds " + std::to_string(values.size()) + " coefficients, not 42");
    for (int i = 0; i < kPoseCoefficientCount; ++i) pose[i] = values.at(static_cast<std::size_t>(i)).get<double>();
    if (total != nullptr) *total = json.at("objective").at("total").get<double>();
  } catch (const nlohmann::json::exception& e) {
    ThrowFileError(path, std::string("is not a frame result: ") + JsonErrorText(e));
  }
  return pose;
}

// Where a sequence's estimated shape is kept (written before its first frame's result).
std::filesystem::path SequenceShapePath(const std::filesystem::path& out, int first_frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "shape_%07d.json", first_frame);
  return out / "fit" / name;
}

bool EstimatesShape(const FitDatasetOptions& options) { return options.estimate_shape && !options.oracle_shape; }

// Frame f's random stream.
std::uint64_t FrameSeed(std::uint64_t seed, int f) { return seed ^ (static_cast<std::uint64_t>(f) * 0x9E3779B97F4A7C15ull); }

// Where a sequence's fit stands after a frame: the last two poses, the last objective, the hand's
// observed centre.
struct SequenceState {
  PoseCoefficients previous = PoseCoefficients::Zero();
  PoseCoefficients before_previous = PoseCoefficients::Zero();
  bool have_velocity = false;
  double previous_value = 0;
  // (GCC 12 misreads std::optional of Eigen types as maybe-uninitialised, hence the flag.)
  Eigen::Vector3d previous_center = Eigen::Vector3d::Zero();
  bool have_previous_center = false;
};

// One frame's fit in a sequence.
struct FrameFit {
  FitFrameResult result;
  // No camera saw the hand (every mask empty: it left the view, or the forest missed it): the frame
  // keeps the previous frame's pose unfitted, and the sequence goes on from it.
  bool hand_seen = true;
  bool restarted = false;
  double start_hidden = 0;  // the start pose's hidden share
  double seconds = 0;
};

int CountFrames(const std::filesystem::path& data) {
  int frames = 0;
  std::error_code ec;
  while (std::filesystem::exists(data / DatasetFrameFileName(FrameKind::kDepth, 1, frames + 1), ec)) ++frames;
  if (frames == 0) ThrowFileError(data / DatasetFrameFileName(FrameKind::kDepth, 1, 1), "is missing: no frames to fit");
  return frames;
}

std::vector<Camera> LoadFitCameras(const FitDatasetOptions& options) {
  const std::filesystem::path rig_path = options.data / "cameras.json";
  std::error_code ec;
  std::vector<Camera> rig;
  if (std::filesystem::exists(rig_path, ec)) {
    rig = ReadCameraRigFile(rig_path);
  } else {
    rig.push_back(LoadCamera(options.camera));
  }
  std::vector<Camera> cameras;
  for (int k : options.cameras) {
    if (k > static_cast<int>(rig.size())) {
      ThrowFileError(rig_path, "places " + std::to_string(rig.size()) + " camera(s); camera " + std::to_string(k) +
                                   " needs its extrinsics there");
    }
    cameras.push_back(rig[static_cast<std::size_t>(k - 1)]);
  }
  return cameras;
}

// Sequences: the users of synth's manifest (one sequence a user), else the whole dataset as one; each
// fitted with options.shape, or with its user's true shape under oracle_shape.
std::vector<Sequence> LoadSequences(const FitDatasetOptions& options, int frames) {
  const std::filesystem::path manifest_path = options.data / "manifest.json";
  std::error_code ec;
  std::vector<Sequence> sequences;
  if (std::filesystem::exists(manifest_path, ec)) {
    for (const DatasetUser& user : ReadDatasetUsers(manifest_path)) {
      Sequence sequence;
      sequence.first = user.first_frame;
      sequence.last = std::min(frames, user.last_frame);
      sequence.shape = options.oracle_shape ? user.shape : options.shape;
      if (sequence.first <= sequence.last) sequences.push_back(sequence);
    }
  }
  if (options.oracle_shape && sequences.empty()) {
    ThrowFileError(manifest_path, "holds no users, whose true shapes --oracle-shape takes");
  }
  if (sequences.empty()) {
    Sequence whole;
    whole.first = 1;
    whole.last = frames;
    whole.shape = options.shape;
    sequences.push_back(whole);
  }
  return sequences;
}

nlohmann::json TermsToJson(const FitObjectiveTerms& terms) {
  return {{"data", terms.data}, {"prior", terms.prior}, {"interpenetration", terms.interpenetration},
          {"temporal", terms.temporal}, {"total", terms.total}};
}

// The fitted model's depth in camera k, at the camera's full resolution.
cv::Mat RenderFittedDepth(DepthRenderer& renderer, const PoseCoefficients& pose, double scale, const Camera& camera) {
  TileLayout layout;
  layout.camera = camera.intrinsics;
  layout.camera_from_model = camera.camera_to_reference.inverse();
  layout.tiles_per_row = 1;
  renderer.RenderTiles(std::span<const PoseCoefficients>(&pose, 1), scale, layout);
  cv::Mat depth;
  renderer.ReadTiles().convertTo(depth, CV_16UC1);
  return depth;
}

// Frame f's depth and hand mask for every camera: the forest's, or the dataset's mask files.
void LoadFrame(const FitDatasetOptions& options, const std::vector<Camera>& cameras, const DecisionForest* forest,
               int f, std::vector<cv::Mat>& depth, std::vector<cv::Mat>& masks) {
  std::error_code ec;
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    const int camera_number = options.cameras[k];
    depth[k] = ReadDepthPng(options.data / DatasetFrameFileName(FrameKind::kDepth, camera_number, f), cameras[k].intrinsics);
    if (options.dataset_masks) {
      const std::filesystem::path mask_path = options.data / DatasetFrameFileName(FrameKind::kMask, camera_number, f);
      if (!std::filesystem::exists(mask_path, ec)) ThrowFileError(mask_path, "is missing (the dataset's masks were asked for)");
      masks[k] = ReadPng(mask_path);
      CheckInput(masks[k].type() == CV_8UC1 && masks[k].size() == depth[k].size(), mask_path.string(),
                 "must be an 8-bit grey mask of the depth's size");
    } else {
      masks[k] = CleanHandMask(forest->HandProbability(depth[k], options.forest_inference), depth[k], options.mask);
    }
  }
}

// Whether this run fits sequence s (0-based): its shard's, and none in a merge.
bool FitsSequence(const FitDatasetOptions& options, std::size_t s) {
  return !options.merge_shards && static_cast<int>(s % static_cast<std::size_t>(options.shards)) == options.shard - 1;
}

// Refuses the merge while frames are missing, naming the shards that have not finished them.
void CheckEveryShardFinished(const FitDatasetOptions& options, const std::vector<Sequence>& sequences) {
  std::vector<int> missing(static_cast<std::size_t>(options.shards), 0), first(missing);
  std::error_code ec;
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    const std::size_t k = s % static_cast<std::size_t>(options.shards);
    for (int f = sequences[s].first; f <= sequences[s].last; ++f) {
      if (std::filesystem::exists(FrameResultPath(options.out, f), ec)) continue;
      if (missing[k]++ == 0) first[k] = f;
    }
  }
  std::string text;
  int unfinished = 0;
  for (std::size_t k = 0; k < missing.size(); ++k) {
    if (missing[k] == 0) continue;
    ++unfinished;
    text += (text.empty() ? "" : "; ") + std::string("shard ") + std::to_string(k + 1) + "/" + std::to_string(options.shards) +
            " lacks " + std::to_string(missing[k]) + (missing[k] == 1 ? " frame" : " frames") + ", the first " +
            std::to_string(first[k]);
  }
  if (unfinished == 0) return;
  ThrowFileError(options.out, "cannot be merged: " + text + " (no fit/frame_*.json; rerun " +
                                  (unfinished == 1 ? "that shard" : "those shards") + ", then the merge)");
}

}  // namespace

FitFrameOptions SequenceFrameOptions() {
  FitFrameOptions options;
  options.finger_generations = 5;
  return options;
}

void FitDatasetOptions::Check() const {
  CheckInput(!data.empty() && !out.empty(), "fit-dataset", "a data folder and an output folder are needed");
  CheckInput(!init.empty(), "fit-dataset", "a start pose file (--init) is needed");
  CheckInput(!cameras.empty() && cameras.size() <= 3, "fit-dataset", "1 to 3 cameras are needed");
  for (int k : cameras) CheckInput(k >= 1 && k <= 3, "fit-dataset", "cameras are numbered 1 to 3");
  shape.Check();
  CheckInput(shards >= 1 && shard >= 1 && shard <= shards, "fit-dataset", "the shard must be k/n with 1 <= k <= n");
  CheckInput(max_frames >= 0, "fit-dataset", "max_frames must be >= 0");
  CheckInput(restart_ratio == 0 || restart_ratio > 1, "fit-dataset", "restart_ratio must be 0 or > 1");
  CheckInput(restart_widening >= 1, "fit-dataset", "restart_widening must be >= 1");
  CheckInput(finger_restart_max_hidden >= 0 && finger_restart_max_hidden <= 1, "fit-dataset",
             "finger_restart_max_hidden must lie in [0, 1]");
  CheckInput(occlusion_mm >= 0, "fit-dataset", "occlusion_mm must be >= 0");
  CheckInput(finger_restart_min_cameras >= 1 && finger_restart_min_cameras <= 3, "fit-dataset",
             "finger_restart_min_cameras must lie in [1, 3]");
  frame.Check();
  objective.Check();
  mask.Check();
  forest_inference.Check();
  CheckInput(calibration_candidates >= 1 && calibration_frames >= 1 && scale_search_frames >= 1, "fit-dataset",
             "calibration_candidates, calibration_frames and scale_search_frames must be >= 1");
  CheckInput(std::is_sorted(scale_search.begin(), scale_search.end()) &&
                 std::all_of(scale_search.begin(), scale_search.end(), [](double f) { return f > 0 && std::isfinite(f); }),
             "fit-dataset", "scale_search must hold increasing positive factors");
  calibration.Check();
}

FitDatasetReport FitDataset(const HandModel& base_model, const FitDatasetOptions& options, const DecisionForest* forest,
                            const ProgressCallback& progress) {
  options.Check();
  CheckInput(forest != nullptr || options.dataset_masks, "fit-dataset", "a forest is needed to find the hand masks");
  const std::vector<Camera> cameras = LoadFitCameras(options);
  FitDatasetReport report;
  report.frames = CountFrames(options.data);
  if (options.max_frames > 0) report.frames = std::min(report.frames, options.max_frames);
  const std::vector<Sequence> sequences = LoadSequences(options, report.frames);
  const std::vector<PoseCoefficients> init = ReadPoseFile(options.init);
  if (init.size() != 1 && static_cast<int>(init.size()) < report.frames) {
    ThrowFileError(options.init, "holds " + std::to_string(init.size()) + " poses: one (frame 1) or one per frame (" +
                                     std::to_string(report.frames) + ") is needed");
  }
  for (const Sequence& sequence : sequences) {
    if (sequence.first > 1 && init.size() == 1) {
      ThrowFileError(options.init, "holds frame 1's pose only, but a sequence starts at frame " +
                                       std::to_string(sequence.first) + ": give one pose per frame");
    }
  }
  std::error_code ec;  // the folders are made by the first frame's writes
  for (const std::filesystem::path& folder : {options.out, options.out / "fit"}) RemoveDeadWritersTemporaries(folder);

  // Progress counts frames: those to fit, and those a shape estimate fits first.
  int total_to_fit = 0;
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    if (!FitsSequence(options, s)) continue;
    const int length = sequences[s].last - sequences[s].first + 1;
    total_to_fit += length;
    if (EstimatesShape(options) && !std::filesystem::exists(SequenceShapePath(options.out, sequences[s].first), ec)) {
      total_to_fit += std::min(length, options.calibration_candidates);
    }
  }
  const EglContext context;
  double objective_sum = 0;
  int visited = 0;
  std::vector<cv::Mat> depth(cameras.size()), masks(cameras.size());
  std::vector<PoseCoefficients> guesses;
  guesses.reserve(1);
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    if (!FitsSequence(options, s)) continue;
    const Sequence& sequence = sequences[s];
    FitObjective objective(context, base_model, cameras, options.objective);
    DepthRenderer full_renderer(context, base_model, FullFrameRendererOptions());
    DepthRendererOptions hand_only = FullFrameRendererOptions();
    hand_only.hidden_joints = {kForearmJointName};
    DepthRenderer visibility_renderer(context, base_model, hand_only);
    // The user's model, which the objective and the two renderers draw.
    HandShape shape;
    std::unique_ptr<HandModel> model;
    const auto set_shape = [&](const HandShape& new_shape) {
      auto shaped = std::make_unique<HandModel>(ApplyHandShape(base_model, new_shape));
      objective.SetShape(new_shape);
      full_renderer.SetModel(*shaped);
      visibility_renderer.SetModel(*shaped);
      model = std::move(shaped);
      shape = new_shape;
    };
    // The model's share hidden behind something that is not the hand, over every camera of the frame.
    const auto hidden_fraction = [&](const PoseCoefficients& pose) {
      HandVisibility visibility;
      for (std::size_t k = 0; k < cameras.size(); ++k) {
        visibility += MeasureHandVisibility(depth[k], masks[k], RenderFittedDepth(visibility_renderer, pose, shape.scale, cameras[k]),
                                            options.occlusion_mm);
      }
      return visibility.HiddenFraction();
    };
    // Fits frame f from the sequence's state, which it then moves on to frame f.
    const auto fit_frame = [&](int f, SequenceState& state) {
      FrameFit fit;
      // The hand's observed centre of frame f - 1, when a resume skipped it.
      if (options.follow_hand && f > sequence.first && !state.have_previous_center) {
        LoadFrame(options, cameras, forest, f - 1, depth, masks);
        const std::optional<Eigen::Vector3d> before = HandPointsCenter(depth, masks, cameras);
        state.have_previous_center = before.has_value();
        if (before) state.previous_center = *before;
      }
      LoadFrame(options, cameras, forest, f, depth, masks);
      const std::optional<Eigen::Vector3d> center =
          options.follow_hand ? HandPointsCenter(depth, masks, cameras) : std::nullopt;
      const auto began = std::chrono::steady_clock::now();
      const std::vector<ObservedHand> observed = objective.ObserveFrame(depth, masks);
      fit.hand_seen = std::any_of(observed.begin(), observed.end(),
                                  [](const ObservedHand& view) { return view.hand_pixels > 0 && !view.region.empty(); });
      if (!fit.hand_seen) {
        fit.result.pose = state.previous;
        fit.start_hidden = 0;
        state.before_previous = state.previous;
        state.have_velocity = false;
        state.have_previous_center = false;
        return fit;
      }
      objective.SetFrame(observed);
      if (f > sequence.first) {
        objective.SetTemporalAnchor(state.previous);
      } else {
        objective.ClearTemporalAnchor();
      }
      FitFrameOptions frame_options = options.frame;
      frame_options.swarm.seed = FrameSeed(options.seed, f);
      // The start: the previous frame's pose, moved on by its last step (constant velocity).
      PoseCoefficients start = state.previous;
      if (options.predict_motion && state.have_velocity) start += state.previous - state.before_previous;
      // ... and moved as the hand's observed points moved since then.
      if (f > sequence.first && center && state.have_previous_center) start.head<3>() += *center - state.previous_center;
      // The constant-velocity guess (with predict_motion the start is that guess already).
      guesses.clear();
      if (options.motion_guess && state.have_velocity && !options.predict_motion) {
        guesses.push_back(start + (state.previous - state.before_previous));
      }
      fit.start_hidden = hidden_fraction(start);
      if (fit.start_hidden > options.finger_restart_max_hidden ||
          objective.active_cameras() < options.finger_restart_min_cameras) {
        frame_options.finger_generations = 0;
      }
      fit.result = FitFrame(objective, start, frame_options, guesses);
      if (options.restart_ratio > 0 && f > sequence.first && fit.result.terms.total > options.restart_ratio * state.previous_value) {
        FitFrameOptions wide = frame_options;
        wide.position_radius_mm *= options.restart_widening;
        wide.orientation_radius *= options.restart_widening;
        wide.angle_radius_fraction *= options.restart_widening;
        wide.swarm.max_generations = static_cast<int>(wide.swarm.max_generations * options.restart_widening);
        wide.swarm.seed ^= 0x5bd1e995ull;
        const FitFrameResult retry = FitFrame(objective, start, wide, guesses);
        fit.restarted = true;
        if (retry.terms.total < fit.result.terms.total) fit.result = retry;
      }
      fit.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
      state.before_previous = state.previous;
      state.have_velocity = f > sequence.first;
      state.previous = fit.result.pose;
      state.previous_value = fit.result.terms.total;
      state.have_previous_center = center.has_value();
      if (center) state.previous_center = *center;
      return fit;
    };
    const PoseCoefficients& first_pose = init[init.size() == 1 ? 0 : static_cast<std::size_t>(sequence.first - 1)];

    if (!EstimatesShape(options)) {
      set_shape(sequence.shape);
    } else {
      const std::filesystem::path shape_path = SequenceShapePath(options.out, sequence.first);
      if (std::filesystem::exists(shape_path, ec)) {  // resume
        set_shape(ReadHandShapeFile(shape_path));
      } else {
        for (int f = sequence.first; f <= sequence.last; ++f) {
          if (std::filesystem::exists(FrameResultPath(options.out, f), ec)) {
            ThrowFileError(FrameResultPath(options.out, f), "was fitted without an estimated shape (" + shape_path.string() +
                                                                " is missing): fit into an empty folder, or give the shape (--shape)");
          }
        }
        // The first frames fitted from the start pose at each of a few scales, the best scale kept
        // (fits that start from the same pose, not from poses fitted with one of the scales); the
        // candidate frames fitted on with it; the shape calibrated on a spread of them.
        const auto began = std::chrono::steady_clock::now();
        const int last_candidate = std::min(sequence.last, sequence.first + options.calibration_candidates - 1);
        const int last_scale_frame = std::min(last_candidate, sequence.first + options.scale_search_frames - 1);
        // One scale's fit of the first frames: the state after them, their poses, their F.
        struct ScaleFit {
          double scale = 1;
          SequenceState state;
          std::vector<PoseCoefficients> poses;
          std::vector<bool> seen;  // whether a camera saw the hand in each frame
          double value = 0;
        };
        const auto fit_first_frames = [&](double scale) {
          ScaleFit fit;
          fit.scale = scale;
          HandShape candidate = sequence.shape;
          candidate.scale = scale;
          set_shape(candidate);
          fit.state.previous = fit.state.before_previous = first_pose;
          for (int f = sequence.first; f <= last_scale_frame; ++f) {
            const FrameFit frame = fit_frame(f, fit.state);
            fit.poses.push_back(frame.result.pose);
            fit.seen.push_back(frame.hand_seen);
            fit.value += frame.result.terms.total;
          }
          return fit;
        };
        std::vector<ScaleFit> fits;
        if (options.scale_search.empty()) {
          fits.push_back(fit_first_frames(sequence.shape.scale));
        } else {
          for (double factor : options.scale_search) fits.push_back(fit_first_frames(sequence.shape.scale * factor));
        }
        // The best, refined by a parabola through it and its neighbours.
        const auto lowest = [&] {
          return static_cast<std::size_t>(std::min_element(fits.begin(), fits.end(), [](const ScaleFit& a, const ScaleFit& b) {
                   return a.value < b.value;
                 }) - fits.begin());
        };
        // Where no first frame shows the hand every scale scores 0: the start's is kept.
        const bool any_seen = std::find(fits.front().seen.begin(), fits.front().seen.end(), true) != fits.front().seen.end();
        std::size_t best = lowest();
        if (any_seen && best > 0 && best + 1 < options.scale_search.size()) {
          const std::optional<double> vertex =
              ParabolaVertex(fits[best].scale, 0.5 * (fits[best + 1].scale - fits[best - 1].scale), fits[best - 1].value,
                             fits[best].value, fits[best + 1].value);
          if (vertex) {
            fits.push_back(fit_first_frames(*vertex));
            best = lowest();
          }
        }
        HandShape start_shape = sequence.shape;
        if (any_seen) start_shape.scale = fits[best].scale;
        set_shape(start_shape);
        SequenceState state = fits[best].state;
        // The candidates that show the hand, by their frame's offset in the sequence.
        std::vector<PoseCoefficients> fitted;
        std::vector<int> offsets;
        for (std::size_t i = 0; i < fits[best].poses.size(); ++i) {
          if (!fits[best].seen[i]) continue;
          fitted.push_back(fits[best].poses[i]);
          offsets.push_back(static_cast<int>(i));
        }
        visited += last_scale_frame - sequence.first + 1;
        for (int f = last_scale_frame + 1; f <= last_candidate; ++f, ++visited) {
          const FrameFit frame = fit_frame(f, state);
          if (frame.hand_seen) {
            fitted.push_back(frame.result.pose);
            offsets.push_back(f - sequence.first);
          }
          if (progress) progress(visited + 1, total_to_fit);
        }
        std::vector<CalibrationFrame> frames;
        if (!fitted.empty()) {
          for (int index : ChooseCalibrationFrames(fitted, options.calibration_frames)) {
            CalibrationFrame frame;
            frame.depth.resize(cameras.size());
            frame.masks.resize(cameras.size());
            LoadFrame(options, cameras, forest, sequence.first + offsets[static_cast<std::size_t>(index)], frame.depth, frame.masks);
            frame.pose = fitted[static_cast<std::size_t>(index)];
            frames.push_back(std::move(frame));
          }
        }
        HandShapeCalibrationOptions calibration = options.calibration;
        calibration.pose_step.swarm.seed = FrameSeed(options.seed, sequence.first) ^ 0x2545f4914f6cdd1dull;
        // No candidate showing the hand: the start shape, unestimated.
        const HandShape estimated =
            frames.empty() ? start_shape : CalibrateHandShape(objective, frames, start_shape, calibration).shape;
        set_shape(estimated);
        WriteHandShapeFile(shape_path, estimated);
        report.calibration_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
        ++report.shapes_estimated;
      }
    }

    SequenceState state;
    state.previous = state.before_previous = first_pose;
    for (int f = sequence.first; f <= sequence.last; ++f, ++visited) {
      const std::filesystem::path result_path = FrameResultPath(options.out, f);
      if (std::filesystem::exists(result_path, ec)) {  // resume, the state moved on as fit_frame moves it
        const nlohmann::json done = ReadJsonFile(result_path);
        const bool seen = done.value("hand_seen", true);
        double value = 0;
        state.before_previous = state.previous;
        state.have_velocity = seen && f > sequence.first;
        state.previous = FramePose(done, result_path, &value);
        if (seen) state.previous_value = value;
        state.have_previous_center = false;
        continue;
      }
      const FrameFit fit = fit_frame(f, state);
      const FitFrameResult& result = fit.result;
      if (fit.restarted) ++report.restarts;
      report.seconds += fit.seconds;
      report.evaluations += result.evaluations;
      for (std::size_t k = 0; k < cameras.size(); ++k) {
        WriteDepthPng(options.out / DatasetFrameFileName(FrameKind::kSynthDepth, options.cameras[k], f),
                      RenderFittedDepth(full_renderer, result.pose, shape.scale, cameras[k]), DepthPngEncoding::kNyuPacked);
      }
      nlohmann::json coefficients = nlohmann::json::array();
      for (int i = 0; i < kPoseCoefficientCount; ++i) coefficients.push_back(result.pose[i]);
      const nlohmann::json frame_json = {{"frame", f},
                                         {"coefficients", coefficients},
                                         {"scale", shape.scale},
                                         {"objective", TermsToJson(result.terms)},
                                         {"swarm_objective", result.swarm_value},
                                         {"generations", result.generations},
                                         {"evaluations", result.evaluations},
                                         {"seconds", fit.seconds},
                                         {"restarted", fit.restarted},
                                         {"fingers_moved", result.fingers_moved},
                                         {"start_hidden_fraction", fit.start_hidden},
                                         {"hidden_fraction", hidden_fraction(result.pose)},
                                         {"hand_seen", fit.hand_seen}};
      // Written last: its presence means the frame and its pictures are complete.
      WriteFileAtomically(result_path, frame_json.dump(1) + "\n");
      if (fit.hand_seen) {
        objective_sum += result.terms.total;
      } else {
        ++report.frames_without_hand;
      }
      ++report.frames_fitted;
      if (progress) progress(visited + 1, total_to_fit);
    }
  }
  const int frames_seen = report.frames_fitted - report.frames_without_hand;
  report.mean_objective = frames_seen > 0 ? objective_sum / frames_seen : 0;

  // The summary files, once every frame (of every shard) is there.
  std::vector<PoseCoefficients> poses;
  nlohmann::json per_frame = nlohmann::json::array();
  for (const Sequence& sequence : sequences) {
    for (int f = sequence.first; f <= sequence.last; ++f) {
      const std::filesystem::path result_path = FrameResultPath(options.out, f);
      if (!std::filesystem::exists(result_path, ec)) continue;
      const nlohmann::json frame_json = ReadJsonFile(result_path);
      double total = 0;
      poses.push_back(FramePose(frame_json, result_path, &total));
      per_frame.push_back({{"frame", f},
                           {"objective", total},
                           {"seconds", frame_json.value("seconds", 0.0)},
                           {"restarted", frame_json.value("restarted", false)},
                           {"hand_seen", frame_json.value("hand_seen", true)}});
    }
  }
  report.frames_done = static_cast<int>(poses.size());
  if (options.merge_shards) CheckEveryShardFinished(options, sequences);
  if (report.frames_done < report.frames || (options.shards > 1 && !options.merge_shards)) return report;
  // Each sequence's shape: given, the truth's, or estimated (and kept beside its frames).
  std::vector<HandShape> shapes;
  for (const Sequence& sequence : sequences) {
    shapes.push_back(EstimatesShape(options) ? ReadHandShapeFile(SequenceShapePath(options.out, sequence.first)) : sequence.shape);
  }
  NyuJointData joints;
  joints.joint_names = NyuJointNames();
  joints.joint_uvd.assign(cameras.size(), JointFrames());
  joints.joint_xyz.assign(cameras.size(), JointFrames());
  std::size_t index = 0;
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    const HandModel model = ApplyHandShape(base_model, shapes[s]);
    for (int f = sequences[s].first; f <= sequences[s].last; ++f, ++index) {
      const std::vector<Eigen::Vector3d> keypoints = model.KeypointPositions(poses[index], shapes[s].scale);
      for (std::size_t k = 0; k < cameras.size(); ++k) {
        const Eigen::Isometry3d camera_from_reference = cameras[k].camera_to_reference.inverse();
        JointFrame uvd(kNyuJointCount, 3), xyz(kNyuJointCount, 3);
        for (int j = 0; j < kNyuJointCount; ++j) {
          const Eigen::Vector3d p = camera_from_reference * keypoints[static_cast<std::size_t>(j)];
          xyz.row(j) = NyuXyzFromCameraXyz(p).transpose();
          uvd.row(j) = XyzToUvd(cameras[k].intrinsics, p).transpose();
        }
        joints.joint_uvd[k].push_back(uvd);
        joints.joint_xyz[k].push_back(xyz);
      }
    }
  }
  WritePoseFile(options.out / "coefficients.txt", poses);
  WriteNyuJointData(options.out / kJointDataFileName, joints);
  WriteCameraRigFile(options.out / "cameras.json", cameras);
  nlohmann::json shape_entries = nlohmann::json::array();
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    nlohmann::json entry = HandShapeToJson(shapes[s]);
    entry["first_frame"] = sequences[s].first;
    entry["last_frame"] = sequences[s].last;
    shape_entries.push_back(entry);
  }
  double sum = 0;
  for (const auto& entry : per_frame) sum += entry.at("objective").get<double>();
  const nlohmann::json summary = {{"frames", report.frames},
                                  {"cameras", options.cameras},
                                  {"mean_objective", sum / static_cast<double>(per_frame.size())},
                                  {"shape_source", options.oracle_shape    ? "oracle: the manifest's true shapes"
                                                   : EstimatesShape(options) ? "estimated"
                                                                             : "given"},
                                  {"shapes", shape_entries},
                                  {"per_frame", per_frame}};
  WriteFileAtomically(options.out / "fit_report.json", summary.dump(1) + "\n");
  report.complete = true;
  return report;
}

}  // namespace handpose
