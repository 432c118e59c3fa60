// The objective of model fitting (paper section 4): how badly a pose of the hand model explains the
// depth that 1-3 cameras observed,
//   F(C) = data_weight * sum_cameras Delta_k(C) / n_k  +  prior_weight * Phi(C)  +  interpenetration_weight * P(C)
//          + temporal_weight * T(C),
// with Delta_k = sum over the camera's region of interest of min(|observed - rendered|, clamp_mm) (the
// paper's clamped L1, computed on the GPU by DepthRenderer::ScoreTiles, every tile pixel standing for
// the image pixels it covers) and n_k the camera's observed hand pixels, so that the data term reads
// as a mean error in mm per hand pixel whatever the distance and the number of cameras. Phi is the
// soft bound term and P the sphere-overlap term of the hand model. T, not in the paper and off by
// default, ties the joint angles to an anchor (in a sequence, the previous frame's fit):
//   T(C) = sum over the angles i >= wrist theta of ((C_i - A_i) / (0.1 * range_i))^2,
// so a step of a tenth of an angle's range costs temporal_weight. Where the depth cannot tell (a
// finger curled behind the palm), it keeps the angle where it was instead of letting the swarm walk
// it to a bound; where the depth can tell, the data term outweighs it.
//
// The observed depth is compared as depth only near the hand: within mask_margin_mm of the frame's
// hand mask (the forest's or a given one) in the image and in depth. Elsewhere the camera saw
// something that is not the hand: a model drawn in front of it pays clamp_mm a pixel, a model behind
// it (hidden by the arm, the other hand) nothing. The model's forearm stub is not drawn, since the
// observed hand ends at the wrist. The region of interest of each camera is the mask's bounding box grown
// by region_margin; tiles of tile_size x tile_size pixels show it, 64 poses a render pass.
//
// A render pass is split between the caller's thread and render_threads - 1 RenderThreads, each with
// its own context and renderers drawing a contiguous share of the poses for every camera (llvmpipe
// draws and rasterises on the thread that calls it). Each pose is drawn in the tile it has in the
// whole pass and the cameras' sums are added in camera order, so F does not depend on the number of
// threads.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "handpose/core/camera.h"
#include "handpose/fit/mask_observed_depth.h"
#include "handpose/model/hand_model.h"
#include "handpose/model/hand_shape.h"
#include "handpose/render/depth_renderer.h"
#include "handpose/render/egl_context.h"

namespace handpose {

// The rig's joint of the forearm stub (LibHand's name, kept by the default hand), which fitting
// leaves out of its renderings.
inline constexpr const char* kForearmJointName = "carpals";

struct FitObjectiveOptions {
  // d_max of the data term (mm): the paper's 40 (its published code used 30).
  float clamp_mm = 40;
  // Tile edge (pixels) each pose is rendered at for scoring.
  int tile_size = 64;
  // Triangles of the mesh drawn into tiles (0: the model's own). llvmpipe's cost is in the
  // triangles: 1,000 drew 2.7x the poses a second of the full 3,380, 800 another 1.2x (0.39 mm mean,
  // 2.5 mm worst surface error); 600 was faster still but fitted worse (docs/results.md, "Model fitting").
  int triangles = 800;
  // The same for an objective of one camera: from one view 800 triangles fitted worse (held out,
  // 5.16 mm against 4.50 mm at 1,000; docs/results.md, "Model fitting"), and one view is fast enough
  // at 1,000.
  int single_camera_triangles = 1000;
  // The region of interest: the mask's bounding box grown by this fraction of its size on every side.
  double region_margin = 0.3;
  // Observed depth farther than this (mm, at the hand's depth) from the hand mask is dropped.
  double mask_margin_mm = 10;
  // Leave the model's forearm stub out of the rendering: the observed hand (mask) ends at the wrist,
  // and a stub drawn over masked-out pixels pays clamp_mm each, which pushes the fit to hide it.
  bool hide_forearm = true;
  double data_weight = 1;
  // Phi(C): per radian outside the bounds, times the coefficient's penalty weight (docs/model.md).
  double prior_weight = 1;
  // P(C): per mm of sphere overlap, when two or three cameras see the hand. Chosen at 0.005 when
  // synth's truth overlapped (up to 31 mm a frame), which 0.02 pushed the fingers off; on sequences
  // whose truth does not overlap 0.02 was still no better with three views (four held-out
  // sequences, seed 1: 3.43 mm against 3.15 mm; docs/results.md, "Model fitting").
  double interpenetration_weight = 0.005;
  // P(C)'s weight when one camera sees the hand: from one view the hidden fingers are held mostly
  // by P, and 0.005 was worse there (a held-out sequence: 11.1 mm against 7.5 mm at 0.02).
  double single_view_interpenetration_weight = 0.02;
  // T(C): per squared tenth of each angle's range away from the anchor (0: off).
  double temporal_weight = 0;
  // Threads drawing a render pass, the caller's included; 0: one a core on a software renderer
  // (HANDPOSE_NUM_THREADS caps it), one on a GPU. llvmpipe has no rasteriser threads of its own
  // (egl_context.h), so on a 2-core machine two drawing threads use both cores.
  int render_threads = 0;

  void Check() const;
};

// The terms of F at one pose.
struct FitObjectiveTerms {
  double data = 0;  // weighted
  double prior = 0;
  double interpenetration = 0;
  double temporal = 0;
  double total = 0;
};

class FitObjective {
 public:
  // cameras[0] is the reference camera (the frame the coefficients' position is in); every camera's
  // camera_to_reference places it. model is the base hand, which SetShape shapes (until then: its
  // own shape at scale 1); it must outlive the objective. The context must stay current on this thread.
  FitObjective(const EglContext& context, const HandModel& model, std::vector<Camera> cameras,
               const FitObjectiveOptions& options = {});
  ~FitObjective();
  FitObjective(const FitObjective&) = delete;
  FitObjective& operator=(const FitObjective&) = delete;

  // A frame to fit: per camera a CV_16UC1 depth image (mm, 0 = no reading) and a CV_8UC1 hand mask
  // of its size. A camera whose mask is empty is left out.
  void SetFrame(const std::vector<cv::Mat>& depth, const std::vector<cv::Mat>& hand_masks);
  // The same in two steps, for frames set again and again (the shape calibration's): what each
  // camera observed, near the hand (mask_observed_depth.h), and then the frame from it.
  std::vector<ObservedHand> ObserveFrame(const std::vector<cv::Mat>& depth, const std::vector<cv::Mat>& hand_masks) const;
  void SetFrame(const std::vector<ObservedHand>& observed);
  // The user's hand shape the model is drawn and posed with.
  void SetShape(const HandShape& shape);
  const HandShape& shape() const { return shape_; }
  // The anchor A of T(C) (the previous frame's pose), or none: T = 0.
  void SetTemporalAnchor(const PoseCoefficients& anchor);
  void ClearTemporalAnchor();
  // T(C) unweighted; 0 without an anchor.
  double TemporalPenalty(const PoseCoefficients& pose) const;

  // F of every column (42 coefficients) of particles, in one tiled render per camera and 64 poses.
  void Evaluate(const Eigen::MatrixXd& particles, Eigen::VectorXd& values);
  FitObjectiveTerms EvaluateTerms(const PoseCoefficients& pose);
  // The weight of P(C) for the current frame (by the number of cameras that see the hand).
  double interpenetration_weight() const;

  // Cameras that see the hand in the current frame.
  int active_cameras() const;
  // Threads that draw a render pass (the caller's included).
  int render_threads() const { return static_cast<int>(workers_.size()); }
  // Poses scored since construction.
  std::int64_t evaluations() const { return evaluations_; }
  // The base model with the shape's finger lengths and thickness (its scale is shape().scale).
  const HandModel& model() const { return *shaped_; }
  const std::vector<Camera>& cameras() const { return cameras_; }

 private:
  struct CameraState;
  struct RenderWorker;
  void ScoreData(const Eigen::MatrixXd& particles, Eigen::VectorXd& values);
  // Draws and scores the worker's share of batch_ for every active camera (on the worker's thread).
  void RenderShare(RenderWorker& worker);

  const HandModel& base_;
  std::unique_ptr<HandModel> shaped_;         // base_ with shape_: P(C) and model()
  std::unique_ptr<HandModel> render_base_;    // base_'s mesh as the tiles draw it (decimated)
  std::unique_ptr<HandModel> render_shaped_;  // render_base_ with shape_: what the renderers draw
  HandShape shape_;
  std::vector<Camera> cameras_;
  FitObjectiveOptions options_;
  std::vector<CameraState> states_;
  // workers_[0] draws on the caller's thread with the caller's context; the others on their own.
  std::vector<std::unique_ptr<RenderWorker>> workers_;
  PoseCoefficients anchor_ = PoseCoefficients::Zero();
  bool have_anchor_ = false;
  std::vector<PoseCoefficients> batch_;
  int batch_size_ = 0;  // poses of batch_ in the current pass
  std::int64_t evaluations_ = 0;
};

}  // namespace handpose
