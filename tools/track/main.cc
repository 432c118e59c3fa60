// track: the real-time pipeline over a stream of depth frames (paper Fig. 2): forest -> mask -> crop
// -> ConvNet -> heat-map peaks -> IK -> pose, one line of poses.jsonl a frame.
//   track --input DIR|FILE.png|FILE.oni|openni --out poses.jsonl [--forest forest.bin] [--convnet convnet.bin ...]
//         [--model FILE] [--camera nyu|FILE] [--viz DIR] [--report out.json]
//         [--keypoints FILE [--keypoint-view N]]
// Without --forest and --convnet the shipped models are used (found as core/find_model_file.h says:
// HANDPOSE_MODEL_DIR, the installed share/handpose/models, the source tree's data/models).
// DIR is an NYU dataset directory (depth_<camera>_<frame>.png; --nyu-camera picks the camera) or any
// folder of depth PNGs; FILE.png one depth frame; FILE.oni an OpenNI2 recording and `openni` the first
// live sensor (builds with OpenNI2). A frame that cannot be read or holds no hand gets a line with
// "hand_found": false and the reason, and the run goes on (a stream none of whose frames can be read is
// an error); a missing model or forest stops it before anything is written. Lines are appended to
// <out>.partial as frames are done (so a killed run keeps them; a run that fails removes it) and the
// file is renamed to <out> at the end. --keypoints replaces the ConvNet's keypoints by those of a file (joint
// text, test_predictions.mat or joint_data.mat; entry n for frame n): IK from another detector, or
// from the truth to see what the depth look-up and the IK alone achieve.
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <optional>

#include "common/forest_options.h"
#include "common/option_checks.h"
#include "common/output_checks.h"
#include "common/run_tool.h"
#include "handpose/convnet/convnet_model_file.h"
#include "handpose/convnet/weight_precision.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/find_model_file.h"
#include "handpose/core/png_io.h"
#include "handpose/eval/load_joint_file.h"
#include "handpose/forest/decision_forest.h"
#include "handpose/model/hand_model.h"
#include "handpose/model/mirror_hand_model.h"
#include "handpose/model/thicken_hand_mesh.h"
#include "handpose/track/depth_agreement_scorer.h"
#include "handpose/track/draw_depth_agreement.h"
#include "handpose/track/depth_directory_source.h"
#include "handpose/track/draw_tracked_frame.h"
#include "handpose/track/hand_tracker.h"
#include "handpose/track/multi_hand_tracker.h"
#include "handpose/track/side_deciding_tracker.h"
#include "handpose/track/tracking_summary.h"
#ifdef HANDPOSE_HAVE_OPENNI2
#include "handpose/track/openni2_source.h"
#endif

namespace {

std::unique_ptr<handpose::DepthFrameSource> OpenSource(const std::string& input, const handpose::Camera& camera,
                                                       const handpose::DepthDirectoryOptions& directory) {
  const std::filesystem::path path(input);
  if (input == "openni" || path.extension() == ".oni") {
#ifdef HANDPOSE_HAVE_OPENNI2
    handpose::OpenNi2SourceOptions options;
    if (input != "openni") options.uri = input;
    return std::make_unique<handpose::OpenNi2Source>(options, camera.intrinsics);
#else
    throw handpose::Error(input + ": this build has no OpenNI2 support (install libopenni2-dev and rebuild)");
#endif
  }
  return std::make_unique<handpose::DepthDirectorySource>(path, camera.intrinsics, directory);
}

// The keypoints of frame `number` (1-based) from a joint file, confidence 1 (0 for a NaN row); nullopt
// when the file has no such frame.
std::optional<std::vector<handpose::KeypointObservation>> GivenKeypoints(const handpose::JointFile& file, int number) {
  if (number < 1 || number > static_cast<int>(file.uvd.size())) return std::nullopt;
  const handpose::JointFrame& uvd = file.uvd[static_cast<std::size_t>(number - 1)];
  std::vector<handpose::KeypointObservation> keypoints(static_cast<std::size_t>(uvd.rows()));
  for (Eigen::Index j = 0; j < uvd.rows(); ++j) {
    const bool valid = uvd.row(j).head<2>().allFinite();
    keypoints[static_cast<std::size_t>(j)].uv = valid ? Eigen::Vector2d(uvd.row(j).head<2>().transpose()) : Eigen::Vector2d::Zero();
    keypoints[static_cast<std::size_t>(j)].confidence = valid ? 1.0 : 0.0;
  }
  return keypoints;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Tracks the hand's full pose in a stream of depth frames.", "track"};
  std::vector<std::string> convnet_paths;
  std::string forest_path, input, model_path, camera_name = "nyu", out, viz, report_path;
  handpose::DepthDirectoryOptions directory;
  handpose::HandTrackerOptions options;
  std::string method = handpose::ToString(options.ik.method);
  bool cold = false, mask_centred = false;
  std::string fc_precision = handpose::WeightPrecisionName(options.convnet.fc_precision);
  double fixed_scale = 0;
  std::string keypoints_path;
  int keypoint_view = 1, dof = 23, lm_dof = 0, refine_dof = 23;
  app.add_option("--forest", forest_path, "Forest file (train-forest; default: the shipped forest.bin)")
      ->check(CLI::ExistingFile);
  app.add_option("--convnet", convnet_paths,
                 "ConvNet file (train-convnet; default: the shipped convnet.bin); repeated: an ensemble, the "
                 "networks' heat maps averaged (one pass each)")
      ->check(CLI::ExistingFile);
  app.add_option("--input", input, "Folder of depth PNGs or NYU dataset, one depth PNG, an .oni recording, or 'openni'")->required();
  app.add_option("--model", model_path, "Hand model (default: the default hand; LibHand .dae works)");
  std::string side = "right";
  app.add_option("--side", side,
                 "Which hand is tracked: right, left (the model's mirror image; the network sees the crop mirrored), "
                 "or either (both sides track a track's first frames, and the one whose fits lie nearer their "
                 "keypoints keeps it)")
      ->check(CLI::IsMember({"right", "left", "either"}))
      ->capture_default_str();
  int hand_count = 1;
  app.add_option("--hands", hand_count,
                 "Hands tracked at most: 1, or 2 (hands apart: one forest pass, each hand its own tracker and "
                 "id, \"hand\" in poses.jsonl)")
      ->check(CLI::IsMember({1, 2}))
      ->capture_default_str();
  handpose::SideDecisionOptions decision;
  app.add_option("--side-frames", decision.frames, "--side either: frames with a hand a track's side is decided over")
      ->check(handpose::Count(1, 1000))
      ->capture_default_str();
  app.add_option("--camera", camera_name, "Camera preset (nyu, sr305) or camera file")->capture_default_str();
  app.add_option("--out", out, "poses.jsonl to write")->required();
  app.add_option("--viz", viz,
                 "Write a picture of every frame into this folder (Figure 14), and with --report the depth "
                 "agreement's picture (agreement_<frame>.png: green explained, orange off, red missed, blue "
                 "model outside the mask)");
  app.add_option("--report", report_path,
                 "Write a JSON summary (frames, hands found, stage timings and, unless --no-depth-agreement, how "
                 "well the fitted model explains each frame's depth)");
  bool no_depth_agreement = false;
  handpose::DepthAgreementOptions agreement_options;
  app.add_flag("--no-depth-agreement", no_depth_agreement,
               "Leave the depth agreement out of --report (it renders every pose with EGL, on llvmpipe without a GPU)");
  app.add_option("--agreement-tolerance", agreement_options.tolerance_mm,
                 "Depth agreement: a mask pixel is explained within this of the model's depth (mm)")
      ->check(handpose::FinitePositive())->capture_default_str();
  app.add_option("--nyu-camera", directory.nyu_camera, "Camera of an NYU dataset folder")
      ->check(handpose::Count(1, 3))
      ->capture_default_str();
  app.add_option("--first", directory.first, "First frame (1-based position)")
      ->check(handpose::Count(1, 10 * handpose::kMaxFrames))
      ->capture_default_str();
  app.add_option("--frames", directory.count, "Frames to track (-1: all)")
      ->check(handpose::CountOrMinusOne(1, 10 * handpose::kMaxFrames))
      ->capture_default_str();
  handpose::AddForestInferenceOptions(app, options.forest);
  handpose::AddHandMaskOptions(app, options.mask);
  app.add_option("--ik", method, "IK solver: swarm, lm, swarm+lm, both")->capture_default_str();
  app.add_option("--dof", dof, "IK degrees of freedom: 23 (the paper's reduction) or 42")
      ->check(CLI::IsMember({23, 42}))->capture_default_str();
  app.add_option("--lm-dof", lm_dof,
                 "42: the local solver polishes all 42 coefficients after a swarm in the 23-DOF reduction "
                 "(0: as --dof)")
      ->check(CLI::IsMember({0, 42}))->capture_default_str();
  app.add_option("--lm-iterations", options.ik.lm.max_iterations, "Iterations of the local solver")
      ->check(handpose::Count(1, handpose::kMaxSteps))->capture_default_str();
  app.add_option("--particles", options.ik.swarm_size, "IK swarm size")
      ->check(handpose::Count(2, handpose::kMaxSteps))
      ->capture_default_str();
  app.add_option("--generations", options.ik.generations, "IK swarm generations")
      ->check(handpose::Count(1, handpose::kMaxSteps))
      ->capture_default_str();
  app.add_option("--scale", fixed_scale, "Fix the hand's scale instead of estimating it over the first frames")
      ->check(handpose::FiniteRange(0, 10, handpose::RangeEnd::kOpen, handpose::RangeEnd::kClosed));
  std::optional<double> fixed_thickness;
  app.add_option("--thickness", fixed_thickness,
                 "Fix the hand's surface thickness (mm along the normals at scale 1, as a hand shape file's "
                 "thickness_offset_mm) instead of estimating it with the scale")
      ->check(handpose::FiniteRange(-10, 10, handpose::RangeEnd::kOpen, handpose::RangeEnd::kOpen));
  app.add_flag("--thickness-estimate,!--no-thickness-estimate", options.estimate_thickness,
               "Estimate the surface thickness with the scale from depth (the default), or keep the model's own")
      ->capture_default_str();
  app.add_option("--scale-frames", options.scale_frames, "Frames with a hand the scale is estimated over")
      ->check(handpose::Count(1, handpose::kMaxFrames))->capture_default_str();
  app.add_option("--new-user-after", options.new_user_after_frames,
                 "Frames in a row without a hand after which the next hand's scale and thickness are estimated "
                 "anew (0: never)")
      ->check(handpose::Count(0, handpose::kMaxFrames))->capture_default_str();
  app.add_option("--scale-fit-rounds", options.scale_fit_rounds,
                 "Each frame's depth fit of the scale (and thickness): rounds of matching")
      ->check(handpose::Count(1, handpose::kMaxSteps))->capture_default_str();
  app.add_option("--scale-fit-iterations", options.scale_fit_iterations, "LM iterations a round of that fit")
      ->check(handpose::Count(1, handpose::kMaxSteps))->capture_default_str();
  app.add_flag("--scale-from-depth,!--scale-from-keypoints", options.scale_from_depth,
               "Estimate the scale by fitting the depth pixels and silhouette (with the depth refinement; the "
               "default), or the keypoint targets alone")
      ->capture_default_str();
  app.add_option("--surface-offset", options.depth_lookup.surface_offset_mm,
                 "Depth of a keypoint behind the skin seen at its position (mm)")
      ->check(handpose::Finite())
      ->capture_default_str();
  app.add_option("--radius-offset", options.depth_lookup.radius_offset_factor,
                 "Plus this times the keypoint's sphere radius (at the hand's scale) behind the skin")
      ->check(handpose::FiniteNonNegative())->capture_default_str();
  app.add_option("--occlusion-tolerance", options.ik.objective.occlusion_tolerance_mm,
                 "IK: a keypoint behind its target pays at most about this (mm; 0: plain L2)")
      ->check(handpose::FiniteNonNegative())
      ->capture_default_str();
  app.add_option("--front-tolerance", options.ik.objective.front_tolerance_mm,
                 "IK: a keypoint in front of its target pays at most about this (mm; 0: plain L2)")
      ->check(handpose::FiniteNonNegative())->capture_default_str();
  app.add_option("--image-tolerance", options.ik.objective.image_tolerance_px,
                 "IK: a keypoint far from its target in the image pays at most about this (px; 0: plain L2)")
      ->check(handpose::FiniteNonNegative())->capture_default_str();
  app.add_option("--articulation-prior", options.ik.objective.articulation_prior_weight,
                 "IK: weight of each joint angle's squared change from the previous frame's (per rad^2, against px^2; 0: none)")
      ->capture_default_str()
      ->check(handpose::FiniteNonNegative());
  app.add_option("--depth-weight", options.ik.objective.depth_weight,
                 "IK: weight of a target's depth difference (per mm) against its image difference (per px)")
      ->check(handpose::FiniteNonNegative())->capture_default_str();
  app.add_option("--lookup-window", options.depth_lookup.window,
                 "Side of the window the depth at a keypoint is the median of (odd, px)")
      ->check(handpose::Count(1, 15))
      ->capture_default_str();
  app.add_flag("--lookup-in-mask", options.depth_lookup.in_mask,
               "Look the depth at a keypoint up on the hand's mask only");
  app.add_option("--seed", options.ik.seed, "Seed of the IK swarm")
      ->check(handpose::Seed())
      ->capture_default_str();
  app.add_flag("--filter", options.filter, "Smooth the coefficients with a constant-velocity Kalman filter");
  app.add_option("--restart-residual", options.restart_residual_px,
                 "A fit further than this from its targets (mean px) is not the next frame's start")
      ->check(handpose::FinitePositive())
      ->capture_default_str();
  app.add_option("--restart-residual-mm", options.restart_residual_mm,
                 "Nor is a fit further than this from its 3D targets (mean mm)")
      ->check(handpose::FinitePositive())
      ->capture_default_str();
  app.add_option("--coast-residual", options.coast_residual_mm,
                 "A fit further than this from its 3D targets (mean mm) is reported as the last good fit moved "
                 "with the mask (0: never)")
      ->check(handpose::FiniteNonNegative())
      ->capture_default_str();
  app.add_option("--coast-frames", options.coast_frames, "Frames in a row that may coast at most")
      ->check(handpose::Count(0, handpose::kMaxFrames))
      ->capture_default_str();
  app.add_flag("--coast-follow-depth,!--no-coast-follow-depth", options.coast_follow_depth,
               "While coasting, move the held pose rigidly onto the mask's depth pixels (with the refinement on; on by "
               "default)");
  app.add_flag("--coast-surface-check,!--no-coast-surface-check", options.coast_surface_check,
               "Coast only where the held pose explains the mask's depth pixels and silhouette better than the fit (on by "
               "default)");
  app.add_option("--mask-region", options.mask_region_mm,
                 "Mask clean-up while tracking: keep the largest blob within this of the previous mask centre (mm at "
                 "the hand's depth; 0: the largest of all)")
      ->check(handpose::FiniteNonNegative())->capture_default_str();
  app.add_flag("--cold", cold, "Solve every frame from scratch (no temporal start)");
  app.add_flag("--mask-centred", mask_centred, "Centre the crop on the mask's centroid (no recentring on the keypoints)");
  app.add_flag("--recentre-while-tracking,!--no-recentre-while-tracking", options.recenter_while_tracking,
               "While tracking, run the network again on a crop centred on its first pass's keypoints (the first "
               "pass is centred on the previous pose's; one more network pass a frame). On by default");
  app.add_option("--keypoints", keypoints_path,
                 "Use these keypoints (joint text, test_predictions.mat, joint_data.mat) instead of the ConvNet's")
      ->check(CLI::ExistingFile);
  app.add_option("--keypoint-view", keypoint_view, "Camera of a joint_data.mat given to --keypoints (1-based)")
      ->check(handpose::Count(1, handpose::kMaxCamera))
      ->capture_default_str();
  app.add_option("--refine-weight", options.refine.point_weight,
                 "Pull the pose onto the mask's depth pixels with this total weight (0: off)")
      ->check(handpose::FiniteNonNegative())->capture_default_str();
  app.add_option("--refine-points", options.refine_points, "Depth pixels the refinement uses at most")
      ->check(handpose::Count(1, 1000000))->capture_default_str();
  app.add_option("--refine-tolerance", options.refine.point_tolerance_mm,
                 "A depth pixel the model cannot explain pulls at most about this (mm)")
      ->check(handpose::FinitePositive())->capture_default_str();
  app.add_option("--refine-silhouette", options.refine.silhouette_weight,
                 "Weight that keeps the model's joints within the mask's silhouette (0: none)")
      ->check(handpose::FiniteNonNegative())->capture_default_str();
  app.add_option("--refine-silhouette-tolerance", options.refine.silhouette_tolerance_px,
                 "A joint outside the silhouette pulls at most about this (px)")
      ->check(handpose::FinitePositive())->capture_default_str();
  app.add_option("--refine-rounds", options.refine.rounds, "Rounds of matching the pixels to the mesh")
      ->check(handpose::Count(1, handpose::kMaxSteps))->capture_default_str();
  app.add_option("--refine-iterations", options.refine.iterations_per_round, "LM iterations a round")
      ->check(handpose::Count(1, handpose::kMaxSteps))->capture_default_str();
  app.add_option("--refine-dof", refine_dof, "Coefficients the refinement moves: 23 or 42")
      ->check(CLI::IsMember({23, 42}))->capture_default_str();
  app.add_option("--test-time-crops", options.test_time_crops,
                 "Network passes a frame: the centred crop and up to 4 diagonally shifted ones, keypoints averaged")
      ->check(handpose::Count(1, 5))->capture_default_str();
  app.add_option("--test-time-shift", options.test_time_shift_mm, "Shift of the test-time crops, mm each axis")
      ->check(handpose::FinitePositive())->capture_default_str();
  app.add_option("--peak-threshold", options.peaks.relative_threshold,
                 "Heat-map values under this fraction of the map's maximum are cleared before the peak fit")
      ->check(handpose::FiniteRange(0, 0.99))->capture_default_str();
  app.add_option("--peak-fit-margin", options.peaks.fit_margin_px,
                 "Pixels around the peak's lobe that take part in its Gaussian fit as zeros (heat-map px)")
      ->check(handpose::Count(0, 1000))->capture_default_str();
  app.add_option("--spread-reference", options.spread_weight.reference_sigma,
                 "A heat-map peak wider than this (heat-map px) weighs less in the IK (0: every peak weighs its "
                 "confidence)")
      ->check(handpose::FiniteNonNegative())->capture_default_str();
  app.add_option("--spread-exponent", options.spread_weight.exponent,
                 "A peak wider than --spread-reference weighs (reference / its width)^exponent")
      ->check(handpose::FinitePositive())->capture_default_str();
  app.add_option("--fc-precision", fc_precision, "Storage of the network's fully connected weights: fp32, bf16 or int8")
      ->check(CLI::IsMember({"fp32", "bf16", "int8"}))->capture_default_str();
  std::string refiner_path;
  handpose::KeypointRefinerOptions refiner_options;
  app.add_option("--refiner", refiner_path,
                 "Keypoint refiner (train-convnet --arch refiner): re-estimate each keypoint in a small crop around it")
      ->check(CLI::ExistingFile);
  app.add_option("--refiner-min-confidence", refiner_options.min_confidence,
                 "A refined peak holding less than this share of its map leaves the keypoint")
      ->check(handpose::FiniteRange(0, 1))
      ->capture_default_str();
  app.add_option("--refiner-max-move", refiner_options.max_move,
                 "Nor does one further than this from the crop's centre (fraction of its half side)")
      ->check(handpose::FiniteRange(0, 2, handpose::RangeEnd::kOpen, handpose::RangeEnd::kClosed))
      ->capture_default_str();
  return handpose::RunTool(app, argc, argv, [&] {
    // Outputs that cannot be written are found before the work, not after it.
    // --viz may be the input folder (track_<frame>.png, a name no input has).
    std::vector<handpose::FlagPath> inputs = {{"--forest", forest_path},     {"--input", input},
                                              {"--model", model_path},       {"--camera", camera_name},
                                              {"--keypoints", keypoints_path}, {"--refiner", refiner_path}};
    for (const std::string& path : convnet_paths) inputs.push_back({"--convnet", path});
    handpose::CheckOutputs({{"--out", out}, {"--report", report_path}}, inputs);
    std::vector<handpose::FlagPath> files = inputs;
    files.erase(files.begin() + 1);  // a folder --input may hold --viz
    if (!std::filesystem::is_directory(input)) files.push_back({"--input", input});
    handpose::CheckOutputsAreNotInputs({{"--viz", viz}}, files);
    handpose::CheckOutputsAreNotInputs({{"--viz", viz}, {"--out", out}, {"--report", report_path}}, {});
    handpose::CheckOutputFolders({{"--viz", viz}});
    options.ik.method = handpose::ParseIkMethod(method);
    options.temporal_start = !cold;
    options.ik.reduced = dof == 23;
    options.ik.lm_all_coefficients = lm_dof == 42;
    options.refine.reduced = refine_dof == 23;
    options.recenter_crop = !mask_centred;
    options.convnet.fc_precision = handpose::ParseWeightPrecision(fc_precision);
    options.forest_offsets_for_camera = app.count("--offset-scale") == 0;  // else as given
    if (fixed_scale > 0) {
      options.estimate_scale = false;
      options.scale = fixed_scale;
    }
    if (fixed_thickness) {
      options.estimate_thickness = false;
      options.thickness_mm = *fixed_thickness;
    }
    options.Check();
    forest_path = handpose::FindModelFile(handpose::kDefaultForestFile, "forest", forest_path).string();
    if (convnet_paths.empty()) {
      convnet_paths.push_back(handpose::FindModelFile(handpose::kDefaultConvNetFile, "ConvNet").string());
    }
    std::fprintf(stderr, "track: forest %s, ConvNet %s\n", forest_path.c_str(), convnet_paths.front().c_str());
    const handpose::DecisionForest forest = handpose::ReadForestFile(forest_path);
    std::vector<handpose::ConvNetModel> convnets;
    for (const std::string& path : convnet_paths) convnets.push_back(handpose::ReadConvNetFile(path));
    std::vector<const handpose::ConvNetModel*> networks;
    for (const handpose::ConvNetModel& convnet : convnets) networks.push_back(&convnet);
    const bool either_side = side == "either";
    const handpose::HandModel loaded =
        handpose::LoadHandModel(model_path.empty() ? handpose::DefaultHandModelPath() : std::filesystem::path(model_path));
    // Both sides' models (the right one and its mirror image), whichever is tracked.
    const std::array<handpose::HandModel, 2> models = {handpose::HandModelForSide(loaded, handpose::HandSide::kRight),
                                                       handpose::HandModelForSide(loaded, handpose::HandSide::kLeft)};
    const auto model_of = [&](handpose::HandSide hand) -> const handpose::HandModel& {
      return models[hand == handpose::HandSide::kRight ? 0 : 1];
    };
    const handpose::Camera camera = handpose::LoadCamera(camera_name);
    const std::unique_ptr<handpose::DepthFrameSource> source = OpenSource(input, camera, directory);
    const std::optional<handpose::HandSide> fixed_side =
        either_side ? std::nullopt : std::optional(handpose::ParseHandSide(side, "--side"));
    std::optional<handpose::HandTracker> one_side;
    std::optional<handpose::SideDecidingTracker> both_sides;
    std::optional<handpose::MultiHandTracker> several;
    if (hand_count > 1) {
      if (!keypoints_path.empty()) throw handpose::Error("--keypoints: given keypoints are one hand's (--hands 1)");
      handpose::MultiHandOptions multi;
      multi.max_hands = hand_count;
      multi.side = fixed_side;
      multi.decision = decision;
      several.emplace(forest, networks, loaded, camera.intrinsics, options, multi);
    } else if (either_side) {
      both_sides.emplace(forest, networks, loaded, camera.intrinsics, options, decision);
    } else {
      one_side.emplace(forest, networks, model_of(*fixed_side), camera.intrinsics, options);
    }
    const auto reset = [&] {
      if (one_side) one_side->ResetTemporalState();
      if (both_sides) both_sides->ResetTemporalState();
    };
    const auto tracker = [&]() -> const handpose::HandTracker& { return one_side ? *one_side : both_sides->tracker(); };
    // The depth agreement renders each frame's pose with its side's model.
    std::unique_ptr<handpose::DepthAgreementScorer> scorer;
    if (!report_path.empty() && !no_depth_agreement) {
      try {
        scorer = std::make_unique<handpose::DepthAgreementScorer>(models[0], camera.intrinsics, agreement_options);
        std::fprintf(stderr, "track: depth agreement rendered by %s\n", scorer->renderer().c_str());
      } catch (const handpose::Error& e) {
        std::fprintf(stderr, "track: no depth agreement in the report: %s\n", e.what());
      }
    }
    std::optional<handpose::ConvNetModel> refiner;
    if (!refiner_path.empty()) {
      refiner = handpose::ReadConvNetFile(refiner_path);
      refiner_options.inference = options.convnet;
      refiner_options.depth_lookup = options.depth_lookup;
      if (!one_side) throw handpose::Error("--refiner: the keypoint refiner needs one hand of one side (--side right)");
      one_side->UseKeypointRefiner(*refiner, refiner_options);
    }
    const handpose::JointFile given =
        keypoints_path.empty() ? handpose::JointFile() : handpose::LoadJointFile(keypoints_path, keypoint_view);
    if (!viz.empty()) std::filesystem::create_directories(viz);

    // The poses are streamed into a staging file, flushed a frame at a time, and moved over --out at
    // the end; a failed write (a full disk) stops the run at once, and the staging file goes with it.
    handpose::MakeParentFolder(out);
    const std::filesystem::path partial = handpose::StagingPathFor(out, ".partial");
    std::ofstream lines(partial, std::ios::trunc);
    if (!lines) throw handpose::Error(out + ": cannot write " + partial.string() + ": " + std::strerror(errno));
    struct RemoveUnlessMoved {
      const std::filesystem::path& path;
      bool moved = false;
      ~RemoveUnlessMoved() {
        std::error_code ec;
        if (!moved) std::filesystem::remove(path, ec);
      }
    } staging{partial};
    const auto write_line = [&](const std::string& line) {
      errno = 0;
      lines << line << '\n' << std::flush;
      if (!lines) throw handpose::Error(out + ": write failed: " + std::strerror(errno != 0 ? errno : EIO));
    };
    handpose::TrackingSummary summary;
    std::map<int, handpose::TrackingSummary> per_hand;  // --hands 2: each hand's
    std::map<int, handpose::PoseRecord> last_record;
    Eigen::Matrix3Xf mesh;
    std::optional<handpose::HandModel> thickened;  // the model at the records' thickness and side, for --viz
    double thickened_mm = 0;
    handpose::HandSide thickened_side = handpose::HandSide::kRight;
    int frames_seen = 0, unreadable = 0;
    std::string first_unreadable;
    while (const std::optional<handpose::DepthFrame> frame = source->Next()) {
      ++frames_seen;
      if (!frame->error.empty()) {
        if (unreadable++ == 0) first_unreadable = frame->error;
        std::fprintf(stderr, "track: frame %d skipped: %s\n", frame->number, frame->error.c_str());
        write_line(handpose::PoseRecordToJsonLine(handpose::MissingPoseRecord(frame->number, frame->error)));
        summary.AddMissing(frame->number, frame->error);
        reset();
        continue;
      }
      std::optional<std::vector<handpose::KeypointObservation>> keypoints;
      if (!keypoints_path.empty()) {
        keypoints = GivenKeypoints(given, frame->number);
        if (!keypoints) {
          const std::string why = keypoints_path + " has no keypoints for frame " + std::to_string(frame->number);
          std::fprintf(stderr, "track: frame %d skipped: %s\n", frame->number, why.c_str());
          write_line(handpose::PoseRecordToJsonLine(handpose::MissingPoseRecord(frame->number, why)));
          summary.AddMissing(frame->number, why);
          reset();
          continue;
        }
      }
      // The frame's hands: one tracker's result, or every hand a multi-hand tracker follows.
      std::vector<std::pair<int, const handpose::TrackedFrame*>> hands;
      const handpose::TrackedFrame* single = nullptr;
      if (several) {
        for (const handpose::TrackedHand& hand : several->Track(frame->depth, frame->number)) {
          hands.emplace_back(hand.id, hand.frame);
        }
      } else {
        single = one_side ? &(keypoints ? one_side->TrackWithKeypoints(frame->depth, frame->number, *keypoints)
                                        : one_side->Track(frame->depth, frame->number))
                          : &(keypoints ? both_sides->TrackWithKeypoints(frame->depth, frame->number, *keypoints)
                                        : both_sides->Track(frame->depth, frame->number));
        if (single->hand_found) hands.emplace_back(1, single);
      }
      if (hands.empty()) {
        const std::string note = single ? single->note : "no hand: the forest found no hand-sized region with a pose";
        write_line(handpose::PoseRecordToJsonLine(handpose::MissingPoseRecord(frame->number, note)));
        summary.AddMissing(frame->number, note);
      }
      std::vector<handpose::TrackedFrameOverlay> overlays;
      // --viz: the frame's mask, with several hands the union of theirs.
      cv::Mat masks;
      if (!viz.empty()) masks = single ? single->mask : cv::Mat::zeros(frame->depth.size(), CV_8UC1);
      for (const auto& [id, tracked] : hands) {
        const handpose::PoseRecord& record = tracked->record;
        write_line(handpose::PoseRecordToJsonLine(record));
        if (id == hands.front().first) summary.AddTracked(record);  // the frame's timings: its first hand's
        if (several) {
          per_hand[id].AddTracked(record);
          last_record[id] = record;
        }
        if (scorer) {
          const handpose::DepthAgreement agreement = scorer->Score(frame->depth, tracked->mask, record);
          if (id == hands.front().first) summary.AddDepthAgreement(frame->number, agreement, scorer->options(), scorer->renderer());
          if (several) per_hand[id].AddDepthAgreement(frame->number, agreement, scorer->options(), scorer->renderer());
          if (!viz.empty()) {
            char name[64];
            if (several) {
              std::snprintf(name, sizeof(name), "agreement_%07d_hand%d.png", frame->number, id);
            } else {
              std::snprintf(name, sizeof(name), "agreement_%07d.png", frame->number);
            }
            handpose::WriteColorPng(std::filesystem::path(viz) / name,
                                    handpose::DrawDepthAgreement(frame->depth, tracked->mask, scorer->rendered(), scorer->options()));
          }
        }
        if (viz.empty()) continue;
        if (several) masks |= tracked->mask;
        const handpose::HandModel& model = model_of(record.side);
        handpose::TrackedFrameOverlay& overlay = overlays.emplace_back();
        overlay.crop = tracked->crop;
        overlay.heatmap_size = convnets.front().architecture.heatmap_size;
        overlay.heatmaps = tracked->heatmaps;
        overlay.keypoints = handpose::PoseRecordUvd(record);
        if (record.thickness_mm != 0 &&
            (!thickened || thickened_mm != record.thickness_mm || thickened_side != record.side)) {
          thickened.emplace(handpose::ThickenHandMesh(model, record.thickness_mm));
          thickened_mm = record.thickness_mm;
          thickened_side = record.side;
        }
        const handpose::HandModel& posed = record.thickness_mm != 0 ? *thickened : model;
        posed.PoseMesh(record.coefficients, record.scale, mesh);  // the reported pose
        overlay.mesh_positions = mesh;
        overlay.triangles = handpose::Triangles(model.mesh());
      }
      if (!viz.empty()) {
        if (single && !single->hand_found) {  // the crop and heat maps of a frame without a pose
          handpose::TrackedFrameOverlay& overlay = overlays.emplace_back();
          overlay.crop = single->crop;
          overlay.heatmap_size = convnets.front().architecture.heatmap_size;
          overlay.heatmaps = single->heatmaps;
        }
        char name[64];
        std::snprintf(name, sizeof(name), "track_%07d.png", frame->number);
        handpose::WriteColorPng(std::filesystem::path(viz) / name,
                                handpose::DrawTrackedFrame(frame->depth, masks, camera.intrinsics, overlays));
      }
    }
    // A stream none of whose frames could be read is a bad input, not a run without a hand.
    if (frames_seen > 0 && unreadable == frames_seen) throw handpose::Error(first_unreadable);
    lines.close();
    if (!lines) throw handpose::Error(out + ": write failed: " + std::strerror(errno != 0 ? errno : EIO));
    handpose::MoveFileOver(partial, out);
    staging.moved = true;
    nlohmann::json report = several ? summary.ToJson(1.0) : summary.ToJson(tracker().scale(), tracker().thickness_mm());
    if (several) {
      // Each hand's own summary, at the shape its last frame was fitted with.
      report.erase("scale");
      report.erase("thickness_offset_mm");
      report["hands"] = nlohmann::json::array();
      for (const auto& [id, hand_summary] : per_hand) {
        const handpose::PoseRecord& last = last_record.at(id);
        nlohmann::json hand = {{"hand", id}, {"side", handpose::HandSideName(last.side)}};
        hand.update(hand_summary.ToJson(last.scale, last.thickness_mm));
        hand.erase("frames");
        hand.erase("missing");
        report["hands"].push_back(hand);
      }
    }
    std::printf("%s\n", summary.Describe().c_str());
    if (!report_path.empty()) handpose::WriteFileAtomically(report_path, report.dump(2) + "\n");
  });
}
