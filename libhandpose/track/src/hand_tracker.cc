#include "handpose/track/hand_tracker.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "handpose/convnet/preprocess_hand.h"
#include "handpose/core/depth_image.h"
#include "handpose/core/error.h"
#include "handpose/ik/initial_ik_pose.h"
#include "handpose/ik/make_pose_record.h"
#include "handpose/ik/solve_ik_sequence.h"
#include "handpose/track/sample_hand_points.h"

namespace handpose {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Checks the first network against what tracking needs (the others must match it: heatmap_ensemble.h)
// and passes the list on.
std::span<const ConvNetModel* const> CheckedNetworks(std::span<const ConvNetModel* const> convnets) {
  CheckInput(!convnets.empty() && convnets.front() != nullptr, "HandTracker", "no ConvNet given");
  const ConvNetModel& convnet = *convnets.front();
  CheckInput(convnet.architecture.heatmaps == kPoseRecordKeypointCount, "HandTracker",
             "the ConvNet outputs " + std::to_string(convnet.architecture.heatmaps) +
                 " heat maps; tracking needs the 14 NYU evaluation keypoints");
  CheckInput(static_cast<int>(convnet.architecture.banks.size()) == convnet.preprocessing.levels, "HandTracker",
             "the ConvNet's banks do not match its preprocessing's pyramid levels");
  return convnets;
}

DepthRefinementOptions RigidRefinementOptions(DepthRefinementOptions options) {
  options.rigid = true;
  return options;
}

// The refinement's weights, the scale (and the thickness) free, the scale estimate's own rounds
// (scale_from_depth).
DepthRefinementOptions ScaleRefinementOptions(const HandTrackerOptions& tracker) {
  DepthRefinementOptions options = tracker.refine;
  options.fit_scale = true;
  options.fit_thickness = tracker.estimate_thickness;
  options.outline_weight = tracker.scale_fit_outline_weight;
  options.outline_slack_px = tracker.forest.stride;  // the mask's edge is known to a block
  options.rounds = tracker.scale_fit_rounds;
  options.iterations_per_round = tracker.scale_fit_iterations;
  return options;
}

}  // namespace

HandTrackerOptions::HandTrackerOptions() {
  forest.stride = 4;
  convnet.fc_precision = WeightPrecision::kInt8;
  // The IK's real-time configuration (docs/results.md, "Inverse kinematics"): a small swarm from the
  // previous pose, then a few iterations of the dense LM.
  ik.swarm_size = 16;
  ik.generations = 20;
  ik.lm.backend = IkLevenbergMarquardtBackend::kDense;
  ik.lm.max_iterations = 8;
  // The targets' depth is the skin's (plus an offset), and a keypoint may be hidden behind a nearer
  // finger: lying behind a target costs at most ~25 mm; below 20 mm the fits drift behind their
  // targets (docs/results.md, "Tracking").
  ik.objective.occlusion_tolerance_mm = 25;
  // A depth looked up a few pixels beside a thin finger may be that of what lies behind it: lying in
  // front of a target costs at most ~40 mm. With the depth refinement and the coasting below, this
  // lowers the four NYU tuning sequences' mean from 14.4 to 12.5 mm (docs/results.md, "Tracking").
  ik.objective.front_tolerance_mm = 40;
  // The refinement runs near its minimum (5 LM iterations a round; 3 stop well short of it), with the
  // depth pixels and the silhouette at 200 each: against 3 iterations at 100 each, pool-restart-5's
  // four NYU tuning sequences go from 6.61 to 6.09 mm (mean), synth-tuning-sequence from 14.38 to
  // 14.08 (six seeds) and nyu-heldout-sequence from 8.36 to 7.60 (docs/results.md, "Tracking").
  refine.iterations_per_round = 5;
  refine.point_weight = 200;
  refine.point_tolerance_mm = 20;
  refine.silhouette_weight = 200;
  // A fit over 15 mm from its 3D targets is held against the last good fit moved onto the surface,
  // and the one that explains the mask's depth pixels and silhouette better is reported: against a
  // 30 mm bar without that check, pool-restart-5's four NYU tuning sequences go from 6.89 to 6.65 mm,
  // synth-tuning-sequence from 16.01 to 14.74 (six seeds) and nyu-heldout-sequence from 9.08 to 8.59
  // (docs/results.md, "Tracking").
  coast_residual_mm = 15;
  // Each joint angle pays 2500 px^2 a rad^2 of change from the previous frame's: a thumb the heat maps
  // lose for a few frames stays put instead of swinging between its bounds (0.1 rad costs as much as
  // 25 px^2 of image residual). At 3000 the prior took the four NYU tuning sequences' mean from
  // 10.4-10.6 to 10.0-10.1 mm; with the surface-checked coasting 2500 does a little better on them
  // (6.65 -> 6.61 mm; synth-tuning-sequence 14.74 -> 14.38; docs/results.md, "Tracking").
  ik.objective.articulation_prior_weight = 2500;
  // A joint lies behind the skin seen at it by about its sphere's radius (5-6 mm at a fingertip, 15 at
  // the palm) rather than one 10 mm for all: with convnet-base the four NYU tuning sequences go from
  // 11.24 to 10.87 mm and synth-tuning-sequence from 20.80 to 20.31, with the true keypoints from 7.10
  // to 6.72 (docs/results.md, "Tracking").
  depth_lookup.surface_offset_mm = 0;
  depth_lookup.radius_offset_factor = 1;
  // A peak wider than 1.0 heat-map px weighs (1.0 / width)^2 of its confidence, its Gaussian fitted
  // to the lobe and a 1 px ring of zeros around it (which keeps a lobe cut off by the threshold from
  // passing for a wide Gaussian): with pool-restart-5 the four NYU tuning sequences go from 7.16 to
  // 6.89 mm, synth-tuning-sequence from 16.50 to 16.01 (six seeds), nyu-heldout-sequence from 9.76 to
  // 9.08 and synth-heldout-sequence from 14.63 to 13.65 (docs/results.md, "Tracking").
  peaks.fit_margin_px = 1;
  spread_weight.reference_sigma = 1.0;
  spread_weight.exponent = 2;
}

void HandTrackerOptions::Check() const {
  forest.Check();
  mask.Check();
  center.Check();
  convnet.Check();
  peaks.Check();
  spread_weight.Check();
  depth_lookup.Check();
  CheckInput(std::isfinite(min_confidence) && min_confidence >= 0 && min_confidence < 1, "HandTrackerOptions",
             "min_confidence must lie in [0, 1)");
  ik.Check();
  refine.Check();
  CheckInput(refine_points >= 1, "HandTrackerOptions", "refine_points must be >= 1");
  CheckInput(scale_frames >= 1, "HandTrackerOptions", "scale_frames must be >= 1");
  CheckInput(scale_fit_rounds >= 1 && scale_fit_iterations >= 1, "HandTrackerOptions",
             "scale_fit_rounds and scale_fit_iterations must be >= 1");
  CheckInput(std::isfinite(scale) && scale > 0, "HandTrackerOptions", "scale must be positive");
  CheckInput(std::isfinite(thickness_mm) && std::abs(thickness_mm) < 10, "HandTrackerOptions",
             "thickness_mm must lie in (-10, 10)");
  CheckInput(std::isfinite(scale_fit_outline_weight) && scale_fit_outline_weight >= 0, "HandTrackerOptions",
             "scale_fit_outline_weight must be >= 0");
  CheckInput(new_user_after_frames >= 0, "HandTrackerOptions", "new_user_after_frames must be >= 0");
  CheckInput(std::isfinite(restart_residual_px) && restart_residual_px > 0, "HandTrackerOptions",
             "restart_residual_px must be positive");
  CheckInput(std::isfinite(restart_residual_mm) && restart_residual_mm > 0, "HandTrackerOptions",
             "restart_residual_mm must be positive");
  CheckInput(std::isfinite(coast_residual_mm) && coast_residual_mm >= 0, "HandTrackerOptions",
             "coast_residual_mm must be >= 0");
  CheckInput(coast_frames >= 0, "HandTrackerOptions", "coast_frames must be >= 0");
  CheckInput(std::isfinite(mask_region_mm) && mask_region_mm >= 0, "HandTrackerOptions",
             "mask_region_mm must be >= 0 (0: the largest blob every frame)");
  CheckInput(test_time_crops >= 1 && test_time_crops <= 5, "HandTrackerOptions", "test_time_crops must lie in [1, 5]");
  CheckInput(std::isfinite(test_time_shift_mm) && test_time_shift_mm > 0, "HandTrackerOptions",
             "test_time_shift_mm must be positive");
  filter_options.Check();
}

HandTracker::HandTracker(const DecisionForest& forest, const ConvNetModel& convnet, const HandModel& model,
                         const CameraIntrinsics& camera, const HandTrackerOptions& options)
    : HandTracker(forest, std::span<const ConvNetModel* const>(std::array{&convnet}), model, camera, options) {}

HandTracker::HandTracker(const DecisionForest& forest, std::span<const ConvNetModel* const> convnets,
                         const HandModel& model, const CameraIntrinsics& camera, const HandTrackerOptions& options)
    : forest_(&forest),
      model_(&model),
      camera_(camera),
      options_(options),
      center_finder_(options.center),
      networks_(CheckedNetworks(convnets), options.convnet),
      objective_(model, camera, options.ik.objective),
      solver_(objective_, options.ik),
      refiner_(objective_, options.refine),
      coast_refiner_(objective_, RigidRefinementOptions(options.refine)),
      scale_refiner_(objective_, ScaleRefinementOptions(options)),
      filter_(kPoseCoefficientCount, options.filter_options),
      keypoints_(NyuEvaluationKeypoints(model)),
      radii_mm_(keypoints_.size()),
      observations_(keypoints_.size()),
      weighted_uv_(keypoints_.size()),
      confidence_sum_(keypoints_.size()),
      levels_(static_cast<std::size_t>(networks_.preprocessing().levels)),
      mirrored_levels_(levels_.size()),
      scale_(options.scale),
      thickness_(options.thickness_mm) {
  options_.Check();
  camera_.Check();
  // Frames arrive in millimetres (the camera's unit was applied when they were read), so the depth
  // look-ups and the surface points must not apply it again.
  camera_.depth_unit_mm = 1;
  CheckInput(!forest.trees().empty(), "HandTracker", "the forest has no trees");
  if (options_.forest_offsets_for_camera) options_.forest.offset_scale = ForestOffsetScale(camera_);
}

HandTracker::~HandTracker() = default;

void HandTracker::SetHandId(int id) {
  CheckInput(id >= 1, "HandTracker", "a hand id must be >= 1");
  hand_id_ = id;
}

void HandTracker::RestartShapeEstimate() {
  scale_fixed_ = false;
  depth_scales_.clear();
  depth_thicknesses_.clear();
  scale_frames_.clear();
}

void HandTracker::ResetTemporalState() {
  have_previous_ = false;
  have_good_ = false;
  coasted_ = 0;
  filter_.Reset();
}

const TrackedFrame& HandTracker::Track(const cv::Mat& depth, int frame) { return TrackFrame(depth, frame, nullptr); }

const TrackedFrame& HandTracker::TrackWithKeypoints(const cv::Mat& depth, int frame,
                                                    const std::vector<KeypointObservation>& keypoints) {
  CheckInput(keypoints.size() == observations_.size(), "frame " + std::to_string(frame),
             std::to_string(keypoints.size()) + " keypoints given, tracking needs " +
                 std::to_string(observations_.size()));
  return TrackFrame(depth, frame, &keypoints);
}

const TrackedFrame& HandTracker::TrackWithProbability(const cv::Mat& depth, int frame,
                                                      const SharedHandProbability& shared) {
  CheckInput(shared.probability != nullptr && shared.probability->type() == CV_32FC1 &&
                 shared.probability->size() == depth.size(),
             "frame " + std::to_string(frame), "the shared P(hand) must be CV_32FC1 of the frame's size");
  return TrackFrame(depth, frame, nullptr, &shared);
}

const TrackedFrame& HandTracker::TrackFrame(const cv::Mat& depth, int frame,
                                            const std::vector<KeypointObservation>* given,
                                            const SharedHandProbability* shared) {
  const Clock::time_point start = Clock::now();
  CheckDepthImage(depth, "frame " + std::to_string(frame));
  CheckInput(depth.cols == camera_.width && depth.rows == camera_.height, "frame " + std::to_string(frame),
             "depth is " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) + ", the camera's is " +
                 std::to_string(camera_.width) + "x" + std::to_string(camera_.height));
  TrackedFrame& out = result_;
  out.frame = frame;
  out.hand_found = false;
  out.note.clear();
  out.targets.clear();
  out.peaks.clear();
  out.has_hand_center = false;
  out.record = PoseRecord();
  out.record.frame = frame;
  out.record.hand = hand_id_;
  auto& timings = out.record.timings_ms;

  Clock::time_point stage = Clock::now();
  if (shared) {
    timings.emplace_back("forest", shared->forest_ms);
  } else {
    forest_->HandProbability(depth, options_.forest, probability_);
    timings.emplace_back("forest", MillisecondsSince(stage));
  }

  stage = Clock::now();
  const bool warm = options_.temporal_start && have_previous_;
  BlobRegion region;
  const bool near_previous = warm && options_.mask_region_mm > 0;
  if (near_previous) {
    region.center = cv::Point2d(previous_mask_center_.x(), previous_mask_center_.y());
    region.radius_px = options_.mask_region_mm * camera_.fx / previous_mask_center_.z();
  }
  const BlobRegion* kept_region = shared && shared->region ? shared->region : near_previous ? &region : nullptr;
  out.mask = mask_cleaner_.Clean(shared ? *shared->probability : probability_, depth, options_.mask, kept_region);
  const std::optional<Eigen::Vector3d> center = center_finder_.Find(out.mask, depth);
  timings.emplace_back("mask", MillisecondsSince(stage));
  if (!center) {
    out.note = "no hand: the forest found no hand-sized region with depth";
    ResetTemporalState();
    ++frames_without_hand_;
    timings.emplace_back("total", MillisecondsSince(start));
    return out;
  }

  out.hand_center = *center;
  out.has_hand_center = true;
  // The crop's centre. The network was trained on crops centred on the mean of the 14 keypoints,
  // which the mask's centroid only approximates (the mask holds part of the wrist, misses occluded
  // fingers); so while tracking, the first pass is centred on the previous pose's keypoint mean moved
  // as the mask moved, on a cold frame on the mask's centre, and the network runs again centred on its
  // own peaks (on a warm frame only with recenter_while_tracking).
  Eigen::Vector3d crop_center = *center;
  if (warm && options_.recenter_crop) crop_center = previous_keypoint_center_ + (*center - previous_mask_center_);
  const bool second_pass = options_.recenter_crop && (!warm || options_.recenter_while_tracking);
  double preprocess_ms = 0, convnet_ms = 0, peaks_ms = 0;
  if (given) {
    std::copy(given->begin(), given->end(), observations_.begin());
    out.crop = MakeHandCrop(camera_, crop_center, networks_.preprocessing());  // the cold start's depth
    out.heatmaps.clear();
    out.peaks.clear();
  } else if (second_pass) {
    // A first pass finds the keypoints; the kept pass is centred on them.
    RunNetwork(depth, crop_center, out, preprocess_ms, convnet_ms, peaks_ms);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int valid = 0;
    for (const KeypointObservation& observation : observations_) {
      if (observation.confidence <= 0) continue;
      sum += observation.uv;
      ++valid;
    }
    if (valid >= 3) crop_center.head<2>() = sum / valid;
    if (valid >= 3 || options_.test_time_crops > 1) {
      RunNetworkOnTestTimeCrops(depth, crop_center, out, preprocess_ms, convnet_ms, peaks_ms);
    }
  } else {
    RunNetworkOnTestTimeCrops(depth, crop_center, out, preprocess_ms, convnet_ms, peaks_ms);
  }
  previous_mask_center_ = *center;
  timings.emplace_back("preprocess", preprocess_ms);
  timings.emplace_back("convnet", convnet_ms);
  for (std::size_t k = 0; k < keypoints_.size(); ++k) {
    radii_mm_[k] = scale_ * model_->keypoints()[static_cast<std::size_t>(keypoints_[k])].radius_mm;
  }
  if (!given && keypoint_refiner_) {
    stage = Clock::now();
    keypoint_refiner_->Refine(depth, center->z(), observations_, radii_mm_);
    timings.emplace_back("keypoint_refiner", MillisecondsSince(stage));
  }

  stage = Clock::now();
  MakeIkTargets(keypoints_, observations_, depth, camera_, center->z(), options_.depth_lookup, out.targets,
                options_.depth_lookup.in_mask ? out.mask : cv::Mat(), radii_mm_);
  std::erase_if(out.targets, [&](const IkTarget& t) { return t.confidence < options_.min_confidence; });
  timings.emplace_back("targets", peaks_ms + MillisecondsSince(stage));
  if (out.targets.size() < 3) {
    out.note = "no pose: fewer than 3 heat maps with a confident peak";
    ResetTemporalState();
    ++frames_without_hand_;
    timings.emplace_back("total", MillisecondsSince(start));
    return out;
  }

  if (options_.new_user_after_frames > 0 && frames_without_hand_ >= options_.new_user_after_frames) {
    RestartShapeEstimate();
  }
  frames_without_hand_ = 0;
  stage = Clock::now();
  SolvePose(depth, out);
  timings.emplace_back("total", MillisecondsSince(start));
  return out;
}

bool HandTracker::Coast(double residual_mm, const TrackedFrame& out, IkResult& reported) {
  const Eigen::Vector3d center_xyz = UvdToXyz(camera_, previous_mask_center_);  // this frame's
  const auto keep_fit = [&] {
    have_good_ = true;
    good_ = out.ik.coefficients;
    good_center_xyz_ = center_xyz;
    coasted_ = 0;
    return false;
  };
  if (!(residual_mm > options_.coast_residual_mm)) return keep_fit();  // NaN (no 3D targets) is not a reason to coast
  if (!have_good_ || coasted_ >= options_.coast_frames) return false;
  // The held pose, moved as the mask's centre moved since the frame it comes from.
  const bool follow_depth = options_.coast_follow_depth && options_.refine.enabled();  // its points are sampled
  const bool from_coasted = follow_depth && coasted_ > 0;
  PoseCoefficients held = from_coasted ? coast_pose_ : good_;
  held.head<3>() += center_xyz - (from_coasted ? coast_center_xyz_ : good_center_xyz_);  // mm
  if (follow_depth) {
    held = coast_refiner_.Refine(out.targets, points_, silhouette_distance_, held, scale_, thickness_).coefficients;
    // The fit's residual may be large because its targets are wrong (hidden keypoints read the depth
    // in front of them), not the fit: the observed surface, which both poses can be held against,
    // decides.
    if (options_.coast_surface_check &&
        refiner_.SurfaceCost(points_, silhouette_distance_, out.ik.coefficients, scale_, thickness_) <=
            refiner_.SurfaceCost(points_, silhouette_distance_, held, scale_, thickness_)) {
      return keep_fit();
    }
    coast_pose_ = held;
    coast_center_xyz_ = center_xyz;
  }
  ++coasted_;
  reported.coefficients = held;
  reported.value = objective_.Value(reported.coefficients, scale_, out.targets, value_joints_);
  return true;
}

void HandTracker::UseKeypointRefiner(const ConvNetModel& refiner, const KeypointRefinerOptions& options) {
  CheckInput(refiner.architecture.heatmaps == kPoseRecordKeypointCount, "HandTracker",
             "the keypoint refiner outputs " + std::to_string(refiner.architecture.heatmaps) +
                 " heat maps; tracking needs the 14 NYU evaluation keypoints");
  CheckInput(model_->side() == HandSide::kRight, "HandTracker", "the keypoint refiner knows right hands only");
  keypoint_refiner_ = std::make_unique<KeypointRefiner>(refiner, camera_, options);
}

void HandTracker::RunNetwork(const cv::Mat& depth, const Eigen::Vector3d& crop_center, TrackedFrame& out,
                             double& preprocess_ms, double& convnet_ms, double& peaks_ms) {
  Clock::time_point stage = Clock::now();
  const HandInput input = PreprocessHand(depth, camera_, crop_center, networks_.preprocessing());
  out.crop = input.crop;
  // The network knows right hands: a left hand's crop is mirrored into a right hand's, and its heat
  // maps mirrored back (the crop's grid is symmetric about its centre, hand_crop.h).
  const bool mirror = model_->side() == HandSide::kLeft;
  for (std::size_t level = 0; level < input.pyramid.size(); ++level) {
    if (mirror) cv::flip(input.pyramid[level], mirrored_levels_[level], 1);
    levels_[level] = (mirror ? mirrored_levels_[level] : input.pyramid[level]).ptr<float>();
  }
  preprocess_ms += MillisecondsSince(stage);

  stage = Clock::now();
  const std::span<const float> maps = networks_.Run(levels_);
  out.heatmaps.assign(maps.begin(), maps.end());
  convnet_ms += MillisecondsSince(stage);

  stage = Clock::now();
  const int size = networks_.architecture().heatmap_size;
  if (mirror) {
    for (auto row = out.heatmaps.begin(); row != out.heatmaps.end(); row += size) std::reverse(row, row + size);
  }
  out.peaks = FitHeatmapPeaks(out.heatmaps, networks_.architecture().heatmaps, size, options_.peaks);
  for (std::size_t k = 0; k < out.peaks.size(); ++k) {
    observations_[k].uv = out.crop.GridToImage(out.peaks[k].uv, size);
    observations_[k].confidence =
        out.peaks[k].valid ? out.peaks[k].confidence * PeakSpreadWeight(out.peaks[k], options_.spread_weight) : 0.0;
  }
  peaks_ms += MillisecondsSince(stage);
}

void HandTracker::RunNetworkOnTestTimeCrops(const cv::Mat& depth, const Eigen::Vector3d& crop_center,
                                            TrackedFrame& out, double& preprocess_ms, double& convnet_ms,
                                            double& peaks_ms) {
  // The diagonal shifts, in the order they are added; the centred pass runs last, so that out keeps it.
  constexpr int kShifts[4][2] = {{1, 1}, {-1, -1}, {1, -1}, {-1, 1}};
  const int extra = options_.test_time_crops - 1;
  if (extra == 0) {
    RunNetwork(depth, crop_center, out, preprocess_ms, convnet_ms, peaks_ms);
    return;
  }
  std::fill(weighted_uv_.begin(), weighted_uv_.end(), Eigen::Vector2d::Zero());
  std::fill(confidence_sum_.begin(), confidence_sum_.end(), 0.0);
  auto add_pass = [&] {
    for (std::size_t k = 0; k < observations_.size(); ++k) {
      weighted_uv_[k] += observations_[k].confidence * observations_[k].uv;
      confidence_sum_[k] += observations_[k].confidence;
    }
  };
  const double shift_px = options_.test_time_shift_mm * std::abs(camera_.fx) / crop_center.z();
  for (int i = 0; i < extra; ++i) {
    Eigen::Vector3d shifted = crop_center;
    shifted.x() += shift_px * kShifts[i][0];
    shifted.y() += shift_px * kShifts[i][1];
    RunNetwork(depth, shifted, out, preprocess_ms, convnet_ms, peaks_ms);
    add_pass();
  }
  RunNetwork(depth, crop_center, out, preprocess_ms, convnet_ms, peaks_ms);
  add_pass();
  for (std::size_t k = 0; k < observations_.size(); ++k) {
    if (confidence_sum_[k] <= 0) continue;  // no pass found it: the centred pass's (confidence 0) stands
    observations_[k].uv = weighted_uv_[k] / confidence_sum_[k];
    observations_[k].confidence = confidence_sum_[k] / (extra + 1);
  }
}

void HandTracker::SolvePose(const cv::Mat& depth, TrackedFrame& out) {
  Clock::time_point stage = Clock::now();
  const bool warm = options_.temporal_start && have_previous_;
  const PoseCoefficients start =
      warm ? previous_ : InitialIkPose(objective_, out.targets, scale_, out.crop.center_depth_mm);
  // The articulation prior (ik.objective.articulation_prior_weight) is the previous pose, for this
  // frame's solve and refinement only; a cold frame has none.
  if (warm) {
    objective_.SetArticulationPrior(previous_);
  } else {
    objective_.ClearArticulationPrior();
  }
  out.ik = solver_.Solve(out.targets, start, scale_, static_cast<std::uint64_t>(out.frame));
  double ik_ms = MillisecondsSince(stage);  // the IK's stage: all of this but the refinement and coasting
  double refine_ms = -1;
  if (options_.refine.enabled()) {
    stage = Clock::now();
    SampleHandPoints(out.mask, depth, camera_, options_.refine_points, points_);
    if (options_.refine.silhouette_weight > 0) {
      // The distance to the hand's pixels, computed near the hand only: further out the term has
      // long saturated (silhouette_tolerance_px), so a large constant stands in for it there.
      const int margin = static_cast<int>(std::ceil(4 * options_.refine.silhouette_tolerance_px));
      const cv::Rect box = cv::boundingRect(out.mask);
      const cv::Rect near_hand =
          cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
          cv::Rect(0, 0, out.mask.cols, out.mask.rows);
      silhouette_distance_.create(out.mask.size(), CV_32FC1);
      silhouette_distance_.setTo(static_cast<float>(out.mask.cols + out.mask.rows));
      cv::bitwise_not(out.mask(near_hand), not_hand_);
      cv::Mat near_distance = silhouette_distance_(near_hand);
      cv::distanceTransform(not_hand_, near_distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    }
    out.ik.coefficients =
        refiner_.Refine(out.targets, points_, silhouette_distance_, out.ik.coefficients, scale_, thickness_)
            .coefficients;
    refine_ms = MillisecondsSince(stage);
  }
  objective_.ClearArticulationPrior();
  stage = Clock::now();

  if (options_.estimate_scale && !scale_fixed_) {
    if (options_.scale_from_depth && options_.refine.enabled()) {
      // The scale (and thickness) in use is the median of the depth fits so far, so the next frames'
      // fits start nearer. (Their order does not matter, so the median may reorder them in place.)
      const DepthRefinementResult fit =
          scale_refiner_.Refine(out.targets, points_, silhouette_distance_, out.ik.coefficients, scale_, thickness_);
      const auto median = [](std::vector<double>& values) {
        const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
        std::nth_element(values.begin(), middle, values.end());
        return *middle;
      };
      depth_scales_.push_back(fit.scale);
      scale_ = median(depth_scales_);
      if (options_.estimate_thickness) {
        depth_thicknesses_.push_back(fit.thickness_mm);
        thickness_ = median(depth_thicknesses_);
      }
      if (static_cast<int>(depth_scales_.size()) >= options_.scale_frames) {
        scale_fixed_ = true;
        depth_scales_ = {};
        depth_thicknesses_ = {};
      }
      // This frame is reported at the shape now in use: its pose refined once more at it (while the
      // shape is estimated only; on a single frame, the frame's own estimate).
      out.ik.coefficients =
          refiner_.Refine(out.targets, points_, silhouette_distance_, out.ik.coefficients, scale_, thickness_)
              .coefficients;
      out.ik.scale = scale_;
    } else {
      scale_frames_.push_back(out.targets);
      if (static_cast<int>(scale_frames_.size()) >= options_.scale_frames) {
        IkSequenceOptions sequence;
        sequence.solver = options_.ik;
        sequence.scale_frames = options_.scale_frames;
        scale_ = EstimateIkScale(objective_, scale_frames_, sequence);
        scale_fixed_ = true;
        scale_frames_ = {};
      }
    }
  }
  // The reported objective: the targets' and Phi's, without the prior.
  out.ik.value = objective_.Value(out.ik.coefficients, out.ik.scale, out.targets, value_joints_);

  const auto stage_timings = std::move(out.record.timings_ms);
  out.record = MakePoseRecord(objective_, out.frame, out.ik, out.targets);  // the fit's
  out.record.thickness_mm = thickness_;  // the scale and thickness the pose is of
  out.record.hand = hand_id_;
  IkResult reported = out.ik;
  ik_ms += MillisecondsSince(stage);
  double coast_ms = -1;
  bool coasting = false;
  if (options_.coast_residual_mm > 0) {
    stage = Clock::now();
    coasting = Coast(out.record.residual_mm, out, reported);
    coast_ms = MillisecondsSince(stage);
  }
  stage = Clock::now();
  if (options_.filter) {
    const PoseCoefficients measured = reported.coefficients;
    filter_.Update(measured, reported.coefficients);
  }
  // The record is of the reported pose: the fit's, unless it coasted or was filtered.
  if (coasting || options_.filter) {
    out.record = MakePoseRecord(objective_, out.frame, reported, out.targets);
    out.record.thickness_mm = thickness_;
    out.record.hand = hand_id_;
  }
  auto solver_timings = std::move(out.record.timings_ms);
  out.record.timings_ms = stage_timings;
  out.record.timings_ms.insert(out.record.timings_ms.end(), solver_timings.begin(), solver_timings.end());
  ik_ms += MillisecondsSince(stage);
  out.record.timings_ms.emplace_back("ik", ik_ms);
  if (refine_ms >= 0) out.record.timings_ms.emplace_back("refine", refine_ms);
  if (coast_ms >= 0) out.record.timings_ms.emplace_back("coast", coast_ms);
  out.hand_found = true;

  // A poor fit is not a start for the next frame: it would drag the swarm into the same basin.
  have_previous_ = coasting || (out.record.residual_px <= options_.restart_residual_px &&
                                !(out.record.residual_mm > options_.restart_residual_mm));  // NaN passes
  previous_ = coasting ? reported.coefficients : out.ik.coefficients;
  previous_keypoint_center_.setZero();
  for (const PoseRecordKeypoint& keypoint : out.record.keypoints) previous_keypoint_center_ += keypoint.uvd;
  previous_keypoint_center_ /= static_cast<double>(out.record.keypoints.size());
}

}  // namespace handpose
