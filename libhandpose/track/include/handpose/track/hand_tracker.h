// The real-time pipeline of the paper, one depth frame at a time (Fig. 2): the decision forest labels
// the hand's pixels, the mask is cleaned up, the hand's centre picks the crop, the crop becomes the
// ConvNet's input pyramid, the network gives 14 heat maps, their peaks (with the depth at each) become
// IK targets and the IK fits the 42-coefficient model to them, starting from the previous frame's pose.
// Each stage is timed. The per-user scale and surface thickness are estimated over the first frames
// with a hand, then fixed.
//
// Frames go in in order and each result comes out before the next frame is taken, so the latency is
// the frame itself. A frame without a hand (or with fewer than 3 confident heat maps) gives a result
// with hand_found = false and a reason, and the next frame starts cold; so does the frame after a fit
// whose image residual exceeds restart_residual_px or whose 3D residual exceeds restart_residual_mm,
// although that fit is still reported.
//
// The tracker follows the hand its model is: a right hand, or with MirrorHandModel's model a left one,
// for which the network (which knows right hands) sees the crop mirrored and its heat maps are mirrored
// back; everything else runs on the frame as it is.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "handpose/convnet/convnet_model_file.h"
#include "handpose/convnet/fit_heatmap_peak.h"
#include "handpose/convnet/hand_crop.h"
#include "handpose/convnet/heatmap_ensemble.h"
#include "handpose/convnet/inference_engine.h"
#include "handpose/convnet/peak_spread_weight.h"
#include "handpose/core/camera.h"
#include "handpose/forest/clean_hand_mask.h"
#include "handpose/forest/decision_forest.h"
#include "handpose/ik/constant_velocity_filter.h"
#include "handpose/ik/depth_refinement.h"
#include "handpose/ik/ik_solver.h"
#include "handpose/ik/make_ik_targets.h"
#include "handpose/ik/pose_record.h"
#include "handpose/model/hand_model.h"
#include "handpose/track/find_hand_center.h"
#include "handpose/track/keypoint_refiner.h"

namespace handpose {

// The defaults are the real-time ones: forest at stride 4, int8 fully connected weights, the IK's fast
// configuration.
struct HandTrackerOptions {
  // Forest inference (the published code evaluates every 4th pixel) and the mask clean-up.
  ForestInferenceOptions forest;
  // Scale the forest's offsets to the camera's focal length (forest.offset_scale =
  // ForestOffsetScale(camera)), so that a hand at the same distance meets the same features on any
  // camera; off: forest.offset_scale as given.
  bool forest_offsets_for_camera = true;
  HandMaskOptions mask;
  HandCenterOptions center;
  // ConvNet inference: int8 fully connected weights (one scale per row) quarter the memory traffic at
  // no measured accuracy cost (docs/results.md, "Tracking").
  InferenceOptions convnet;
  // Heat maps -> sub-pixel keypoints with confidences (each Gaussian fitted with a 1 px margin of
  // zeros around its lobe), and the depth looked up at each; a keypoint's target lies its sphere's
  // radius behind the skin (surface offset 0, radius factor 1).
  HeatmapPeakOptions peaks;
  DepthLookupOptions depth_lookup;
  // While tracking, the mask's kept blob is the largest whose centroid lies within mask_region_mm (at
  // the hand's depth) of the previous frame's mask centre, the largest of all when none does (beyond
  // the paper): a forearm seen end-on or an object beside the hand can be a larger confident blob than
  // the hand itself (docs/results.md, "Tracking"). 0: the largest, every frame (the paper).
  double mask_region_mm = 100;
  // Centre the crop as the network's training crops were (on the mean of the keypoints): from the
  // previous pose while tracking, by a second pass centred on the first pass's peaks on a cold frame.
  // Off: the mask's centroid.
  bool recenter_crop = true;
  // Run the network a second time on a crop centred on the first pass's keypoints, so that a poor
  // previous pose does not push the crop off the hand (beyond the paper; needs recenter_crop). Costs a
  // second network pass: 11.5 ms a frame on 2 cores instead of 8.9 with int8 weights, for 9.09 -> 8.64
  // mm on the four NYU tuning sequences with pool-restart-1 (docs/results.md, "Tracking").
  bool recenter_while_tracking = true;
  // Test-time crops (beyond the paper): the network's final pass also runs on test_time_crops - 1
  // crops whose centres are moved diagonally by test_time_shift_mm (at the hand's depth), and each
  // keypoint is the confidence-weighted mean of the passes' image positions; the network is not
  // exactly shift-equivariant, so its errors partly average out. 1: the single pass of the paper; at
  // most 5 (the centre and four diagonal shifts). The heat maps and peaks kept in TrackedFrame are the
  // centred pass's.
  int test_time_crops = 1;
  double test_time_shift_mm = 10;
  // Each peak's confidence is scaled down by its width (peak_spread_weight.h; beyond the paper): a
  // wide peak is the network hesitating, and its keypoint is the likelier to be far off. By default
  // peaks wider than 1.0 heat-map px weigh (1.0 / width)^2.
  PeakSpreadWeightOptions spread_weight;
  // Peaks whose confidence (so scaled) is below this give no target.
  double min_confidence = 0.05;
  // The IK: PrPSO on the 23-DOF reduction, then LM (ik_solver.h); by default its real-time
  // configuration (16 particles, 20 generations, 8 iterations of the dense LM), with the previous
  // frame's pose as the articulation prior (ik.objective.articulation_prior_weight 2500) while tracking.
  IkSolverOptions ik;
  // Then pull the pose onto the mask's depth pixels (articulated ICP with the keypoint targets kept,
  // ik/depth_refinement.h; beyond the paper), with at most refine_points of them; on by default
  // (point weight 200, tolerance 20 mm, silhouette weight 200, 3 rounds of 5 LM iterations), off while
  // refine.point_weight is 0.
  DepthRefinementOptions refine;
  int refine_points = 128;
  // Per-user scale: estimated over the first scale_frames frames with a hand, then fixed; or `scale`
  // throughout (estimate_scale false).
  bool estimate_scale = true;
  int scale_frames = 30;
  double scale = 1.0;
  // How it is estimated. true (beyond the paper; while refine is on): each frame's refined pose is
  // fitted once more to the mask's depth pixels and silhouette with the scale free (the depth
  // refinement with fit_scale, scale_fit_rounds x scale_fit_iterations, in the refinement's DOF), and
  // the scale in use is the median of those fits so far. The surface says how large the hand is far
  // better than 14 targets whose depth is read at the skin: with convnet-base on the NYU tuning
  // sequences within 2.7 % (one run 6.4 %) where the keypoint fits were up to 19 % off
  // (docs/results.md, "Tracking"). false: the median of free-scale 42-DOF fits to the frames' keypoint
  // targets (ik/solve_ik_sequence.h), made once at scale_frames, `scale` until then.
  // 10 LM iterations a round, not 5: for the surface facing the camera the thickness and the hand's
  // depth are nearly one direction, and at 5 the thickness stops short (docs/results.md, "Tracking").
  bool scale_from_depth = true;
  int scale_fit_rounds = 5;
  int scale_fit_iterations = 10;
  // The hand's surface thickness (hand_shape.h: mm along the normals at scale 1), which the
  // refinement and the record use: while the scale is estimated
  // from depth (estimate_scale, scale_from_depth, the refinement on), fitted beside it in the same
  // depth fits and fixed with it; else thickness_mm throughout. The default hand is slimmer than
  // many (NYU's test subject among them). The depth look-up's sphere radii stay the model's: with
  // the thickness added to them, the targets move back as it grows and the estimate runs away.
  bool estimate_thickness = true;
  double thickness_mm = 0;
  // The weight of the outline term in those depth fits (DepthRefinementOptions::outline_weight, its
  // slack one block of the forest's stride): the model's rim stays inside the mask, so that the
  // thickness follows the hand's width and not a depth offset or a misplaced finger (without it,
  // synth-heldout-sequence's thickness came out 6.4 mm for a true 0: docs/results.md, "Tracking").
  double scale_fit_outline_weight = 200;
  // After this many frames in a row without a hand, the next hand's scale and thickness are estimated
  // anew (another user may have stepped in), over scale_frames frames from the ones in use, so that
  // the same user's come back close. 0: never (RestartShapeEstimate still does).
  int new_user_after_frames = 90;
  // Start from the previous frame's pose (the paper); false solves every frame cold.
  bool temporal_start = true;
  // A fit whose mean image distance to its targets exceeds this (px) is not used as the next start
  // (20 px: with keypoints 18 px off on average, a lower bar restarted good fits cold; 8 px cost 2.8 mm
  // on a tuning sequence, docs/results.md, "Tracking").
  double restart_residual_px = 20;
  // Nor is a fit whose mean 3D distance to its 3D targets exceeds this (mm): hidden keypoints pay a
  // residual that saturates (ik.objective.occlusion_tolerance_mm), so a hand fitted far behind the
  // observed surface can match its targets in the image and stay there frame after frame.
  double restart_residual_mm = 100;
  // Coast through fits that contradict their targets (edge-on views, where the heat maps disagree):
  // a fit whose mean 3D distance to its 3D targets exceeds coast_residual_mm is reported as the last
  // fit under that bar moved as the mask's centre moved since, for at most coast_frames frames in a
  // row, and that pose is the next frame's start. 0: never (the paper). With coast_surface_check the
  // bar only says which fits to hold against the surface, and 15 mm is best on the NYU tuning
  // sequences, where most good fits lie under 15 mm and the lost ones at 40-130 mm (docs/results.md,
  // "Tracking").
  double coast_residual_mm = 15;
  int coast_frames = 15;
  // While coasting, follow the mask's depth pixels with the held pose as a rigid body (beyond the
  // paper): the depth refinement with refine's weights (and only while it is on) moves the position
  // and orientation alone, the articulation held at the last good fit's, from the previous frame's
  // reported pose moved with the mask; the frame's keypoint targets stay in, with the surface and the
  // silhouette to outweigh them. A hand that turns edge-on goes on turning while its heat maps
  // contradict each other (docs/results.md, "Tracking"). false: the held pose is only moved.
  bool coast_follow_depth = true;
  // And coast only where the held pose, so moved, explains the mask's depth pixels and silhouette
  // better than the fit does (DepthRefiner::SurfaceCost; with coast_follow_depth only): a large
  // residual is as often the targets' fault (a hidden keypoint reads the depth of the finger in front
  // of it) as the fit's, and a held pose moved with a mask whose centre jumps is often worse than the
  // fit (docs/results.md, "Tracking").
  bool coast_surface_check = true;
  // Smooth the coefficients with a constant-velocity Kalman filter (the paper's future work).
  bool filter = false;
  ConstantVelocityFilterOptions filter_options;

  HandTrackerOptions();
  void Check() const;
};

// What a tracker of several hands (multi_hand_tracker.h) gives each hand's tracker: the frame's
// P(hand), computed once for all hands, the time that took, and the blobs the hand's mask may take.
struct SharedHandProbability {
  const cv::Mat* probability = nullptr;  // CV_32FC1 of the frame's size
  double forest_ms = 0;
  const BlobRegion* region = nullptr;  // null: the tracker's own (mask_region_mm while tracking)
};

struct TrackedFrame {
  int frame = 0;
  // Whether a pose was recovered; otherwise `note` says why.
  bool hand_found = false;
  std::string note;
  // The cleaned forest mask (CV_8UC1, 255 = hand; valid until the next Track) and the crop the
  // network saw.
  cv::Mat mask;
  HandCrop crop;
  // The mask's centre (u, v in pixels, depth in mm: HandCenterFinder) where the mask held a hand.
  Eigen::Vector3d hand_center = Eigen::Vector3d::Zero();
  bool has_hand_center = false;
  // The heat maps (valid until the next Track), their peaks and the targets made from them.
  std::vector<float> heatmaps;
  std::vector<HeatmapPeak> peaks;
  std::vector<IkTarget> targets;
  IkResult ik;
  // The poses.jsonl record of the frame (its timings_ms has every stage and "total").
  PoseRecord record;
};

class HandTracker {
 public:
  // forest and model are used by reference and must outlive the tracker (the network's weights are
  // copied). Throws Error when the network does not output the 14 NYU evaluation keypoints or the
  // model lacks one of them.
  HandTracker(const DecisionForest& forest, const ConvNetModel& convnet, const HandModel& model,
              const CameraIntrinsics& camera, const HandTrackerOptions& options = {});
  // The same with an ensemble of networks whose heat maps are averaged (heatmap_ensemble.h): each
  // must read the first's inputs and give its outputs.
  HandTracker(const DecisionForest& forest, std::span<const ConvNetModel* const> convnets, const HandModel& model,
              const CameraIntrinsics& camera, const HandTrackerOptions& options = {});
  ~HandTracker();
  HandTracker(const HandTracker&) = delete;
  HandTracker& operator=(const HandTracker&) = delete;

  // One frame (CV_16UC1 millimetres of the camera's size); the result is valid until the next call.
  const TrackedFrame& Track(const cv::Mat& depth, int frame);
  // The same pipeline with the 14 keypoints' image positions given instead of the ConvNet's (another
  // detector's output, or the truth to measure what the depth look-up and the IK alone achieve): the
  // forest still finds the hand (its depth bounds the look-up); no heat maps are made. keypoints are in
  // the order of the network's maps (NYU evaluation order); a confidence of 0 drops one.
  const TrackedFrame& TrackWithKeypoints(const cv::Mat& depth, int frame,
                                         const std::vector<KeypointObservation>& keypoints);
  // The same as Track with the forest's P(hand) given (the forest does not run) and, where given,
  // the region the mask's blobs must lie in.
  const TrackedFrame& TrackWithProbability(const cv::Mat& depth, int frame, const SharedHandProbability& shared);
  // From the next frame on, the ConvNet's keypoints are refined by this second network
  // (keypoint_refiner.h) before they become targets; refiner must outlive the tracker. Throws Error
  // when it does not output the 14 NYU evaluation keypoints.
  void UseKeypointRefiner(const ConvNetModel& refiner, const KeypointRefinerOptions& options = {});
  // The scale and thickness are estimated again from the next frames with a hand (a new user), from
  // the ones in use.
  void RestartShapeEstimate();
  // The track id its records carry (PoseRecord::hand; 1 unless a tracker of several hands sets it).
  void SetHandId(int id);
  int hand_id() const { return hand_id_; }
  // Forgets the previous pose (the next frame starts cold); the estimated scale is kept.
  void ResetTemporalState();

  double scale() const { return scale_; }
  double thickness_mm() const { return thickness_; }
  bool scale_fixed() const { return scale_fixed_; }
  const HandModel& model() const { return *model_; }
  const CameraIntrinsics& camera() const { return camera_; }

 private:
  // Both entries: the network runs when given is null.
  const TrackedFrame& TrackFrame(const cv::Mat& depth, int frame, const std::vector<KeypointObservation>* given,
                                 const SharedHandProbability* shared = nullptr);
  // Preprocessing, network and peak fits for a crop centred at crop_center (u, v, d); the peaks'
  // image positions go to observations_; the stage times are added to the three totals.
  void RunNetwork(const cv::Mat& depth, const Eigen::Vector3d& crop_center, TrackedFrame& out, double& preprocess_ms,
                  double& convnet_ms, double& peaks_ms);
  // RunNetwork on the centred crop and the test-time crops around it (test_time_crops), the
  // observations averaged over them; out keeps the centred pass's crop, heat maps and peaks.
  void RunNetworkOnTestTimeCrops(const cv::Mat& depth, const Eigen::Vector3d& crop_center, TrackedFrame& out,
                                 double& preprocess_ms, double& convnet_ms, double& peaks_ms);
  // IK from out.targets (temporal or cold start), the depth refinement, the scale estimate, the
  // filter, the record.
  void SolvePose(const cv::Mat& depth, TrackedFrame& out);
  // Coasting (HandTrackerOptions::coast_residual_mm): replaces reported's pose and returns true when
  // out's fit, residual_mm from its 3D targets, contradicts them and a recent good fit can stand in
  // (and, with coast_surface_check, explains the surface better); remembers good fits.
  bool Coast(double residual_mm, const TrackedFrame& out, IkResult& reported);

  const DecisionForest* forest_;
  const HandModel* model_;
  CameraIntrinsics camera_;
  HandTrackerOptions options_;
  HandCenterFinder center_finder_;
  HeatmapEnsemble networks_;  // one network or several, their heat maps averaged
  IkObjective objective_;
  IkSolver solver_;
  DepthRefiner refiner_;
  DepthRefiner coast_refiner_;  // refiner_'s weights, position and orientation only (coast_follow_depth)
  DepthRefiner scale_refiner_;  // refiner_'s weights and the scale (scale_from_depth)
  std::unique_ptr<KeypointRefiner> keypoint_refiner_;  // null: the ConvNet's keypoints as they are
  std::vector<Eigen::Vector3f> points_;  // the mask's points for the refinement, reused
  cv::Mat not_hand_, silhouette_distance_;  // and the distance to its silhouette
  std::vector<RigidTransform<double>> value_joints_;  // the refined pose's objective, reused
  ConstantVelocityFilter filter_;
  std::vector<int> keypoints_;  // model keypoints of the 14 heat maps
  std::vector<double> radii_mm_;  // their sphere radii at the current scale (depth_lookup's radius offset)
  std::vector<KeypointObservation> observations_;
  std::vector<Eigen::Vector2d> weighted_uv_;  // the test-time crops' sums, reused
  std::vector<double> confidence_sum_;
  std::vector<const float*> levels_;  // the pyramid's levels, the network's inputs
  std::vector<cv::Mat> mirrored_levels_;  // a left hand's levels, mirrored (reused)
  int hand_id_ = 1;
  cv::Mat probability_;               // the forest's P(hand), reused frame to frame
  HandMaskCleaner mask_cleaner_;      // and the clean-up's buffers
  // Temporal state.
  bool have_previous_ = false;
  PoseCoefficients previous_ = PoseCoefficients::Zero();
  Eigen::Vector3d previous_keypoint_center_ = Eigen::Vector3d::Zero();  // mean (u, v, d) of its keypoints
  Eigen::Vector3d previous_mask_center_ = Eigen::Vector3d::Zero();
  // Coasting: the last fit under coast_residual_mm, the mask's centre (xyz) then, frames coasted since.
  bool have_good_ = false;
  PoseCoefficients good_ = PoseCoefficients::Zero();
  Eigen::Vector3d good_center_xyz_ = Eigen::Vector3d::Zero();
  int coasted_ = 0;
  // The pose reported on the previous coasted frame and the mask's centre (xyz) then
  // (coast_follow_depth).
  PoseCoefficients coast_pose_ = PoseCoefficients::Zero();
  Eigen::Vector3d coast_center_xyz_ = Eigen::Vector3d::Zero();
  double scale_ = 1.0;
  bool scale_fixed_ = false;
  std::vector<std::vector<IkTarget>> scale_frames_;  // the estimate's frames: their targets,
  std::vector<double> depth_scales_;                 // or their depth fits' scales (scale_from_depth)
  double thickness_ = 0;
  std::vector<double> depth_thicknesses_;            // and thicknesses (estimate_thickness)
  int frames_without_hand_ = 0;                      // in a row, up to this frame
  TrackedFrame result_;
};

}  // namespace handpose
