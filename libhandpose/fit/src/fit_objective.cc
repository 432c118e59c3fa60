#include "handpose/fit/fit_objective.h"

#include <algorithm>
#include <memory>
#include <span>

#include "handpose/core/error.h"
#include "handpose/fit/mask_observed_depth.h"
#include "handpose/model/pose_coefficients.h"

namespace handpose {

// Tiles a render pass holds (the swarm of the paper).
constexpr int kPosesPerPass = 64;
// The rig's joint of the forearm stub (LibHand's name, kept by the default hand).
constexpr const char* kForearmJoint = "carpals";

struct FitObjective::CameraState {
  std::unique_ptr<DepthRenderer> renderer;
  TileLayout layout;
  bool active = false;
  // Image pixels a tile pixel stands for, divided by the hand pixels: turns a tile's sum into a
  // mean error per hand pixel.
  double normaliser = 0;
};

void FitObjectiveOptions::Check() const {
  CheckInput(clamp_mm > 0, "FitObjectiveOptions", "clamp_mm must be positive");
  CheckInput(tile_size >= 8 && tile_size <= 512, "FitObjectiveOptions", "tile_size must lie in [8, 512]");
  CheckInput(triangles >= 0, "FitObjectiveOptions", "triangles must be >= 0");
  CheckInput(region_margin >= 0 && mask_margin_mm >= 0, "FitObjectiveOptions", "margins must be >= 0");
  CheckInput(data_weight > 0 && prior_weight >= 0 && interpenetration_weight >= 0 && temporal_weight >= 0, "FitObjectiveOptions",
             "data_weight must be positive, the other weights >= 0");
}

FitObjective::FitObjective(const EglContext& context, const HandModel& model, std::vector<Camera> cameras,
                           const FitObjectiveOptions& options)
    : model_(model), cameras_(std::move(cameras)), options_(options), batch_(kPosesPerPass, PoseCoefficients::Zero()) {
  options_.Check();
  CheckInput(!cameras_.empty() && cameras_.size() <= 3, "fit", "1 to 3 cameras are needed");
  DepthRendererOptions render_options;
  render_options.max_poses = kPosesPerPass;
  render_options.triangles = options_.triangles;
  if (options_.hide_forearm) render_options.hidden_joints = {kForearmJoint};
  for (const Camera& camera : cameras_) {
    camera.intrinsics.Check();
    CameraState state;
    state.renderer = std::make_unique<DepthRenderer>(context, model_, render_options);
    state.layout.camera = camera.intrinsics;
    state.layout.camera_from_model = camera.camera_to_reference.inverse();
    state.layout.tile_width = state.layout.tile_height = options_.tile_size;
    state.layout.tiles_per_row = 8;
    states_.push_back(std::move(state));
  }
}

FitObjective::~FitObjective() = default;

void FitObjective::SetFrame(const std::vector<cv::Mat>& depth, const std::vector<cv::Mat>& hand_masks, double scale) {
  CheckInput(depth.size() == cameras_.size() && hand_masks.size() == cameras_.size(), "fit",
             "one depth image and one hand mask per camera are needed");
  CheckInput(scale > 0, "fit", "the hand scale must be positive");
  scale_ = scale;
  int active = 0;
  for (std::size_t k = 0; k < cameras_.size(); ++k) {
    const CameraIntrinsics& intrinsics = cameras_[k].intrinsics;
    CheckInput(depth[k].cols == intrinsics.width && depth[k].rows == intrinsics.height, "fit",
               "camera " + std::to_string(k + 1) + ": the depth image is " + std::to_string(depth[k].cols) + "x" +
                   std::to_string(depth[k].rows) + ", the camera " + std::to_string(intrinsics.width) + "x" +
                   std::to_string(intrinsics.height));
    const ObservedHand observed =
        MaskObservedDepth(depth[k], hand_masks[k], intrinsics, options_.mask_margin_mm, options_.region_margin);
    CameraState& state = states_[k];
    state.active = observed.hand_pixels > 0 && !observed.region.empty();
    if (!state.active) continue;
    ++active;
    state.layout.region = observed.region;
    state.renderer->SetObservedDepth(observed.depth);
    const double pixel_area = static_cast<double>(observed.region.area()) / (options_.tile_size * options_.tile_size);
    state.normaliser = pixel_area / observed.hand_pixels;
  }
  CheckInput(active > 0, "fit", "no camera sees the hand (every hand mask is empty)");
  for (CameraState& state : states_) state.normaliser /= active;
}

void FitObjective::SetTemporalAnchor(const PoseCoefficients& anchor) {
  CheckPoseCoefficients(anchor, "fit: temporal anchor");
  anchor_ = anchor;
  have_anchor_ = true;
}

void FitObjective::ClearTemporalAnchor() { have_anchor_ = false; }

double FitObjective::TemporalPenalty(const PoseCoefficients& pose) const {
  if (!have_anchor_) return 0;
  double sum = 0;
  for (int i = coeff::kWristTheta; i < kPoseCoefficientCount; ++i) {
    const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(i)];
    const double step = (pose[i] - anchor_[i]) / (0.1 * (info.upper - info.lower));
    sum += step * step;
  }
  return sum;
}

int FitObjective::active_cameras() const {
  return static_cast<int>(std::count_if(states_.begin(), states_.end(), [](const CameraState& s) { return s.active; }));
}

void FitObjective::ScoreData(const Eigen::MatrixXd& particles, Eigen::VectorXd& values) {
  const auto count = static_cast<int>(particles.cols());
  for (int first = 0; first < count; first += kPosesPerPass) {
    const int n = std::min(kPosesPerPass, count - first);
    for (int i = 0; i < n; ++i) batch_[static_cast<std::size_t>(i)] = particles.col(first + i);
    // Every camera's tiles are drawn before any is scored: on a software renderer the next camera's
    // vertex work on this thread then overlaps the previous camera's rasterisation on the others.
    for (CameraState& state : states_) {
      if (!state.active) continue;
      state.renderer->RenderTiles(std::span<const PoseCoefficients>(batch_.data(), static_cast<std::size_t>(n)), scale_,
                                  state.layout);
    }
    for (CameraState& state : states_) {
      if (!state.active) continue;
      const std::vector<float> sums = state.renderer->ScoreTiles(options_.clamp_mm);
      for (int i = 0; i < n; ++i) values[first + i] += options_.data_weight * state.normaliser * sums[static_cast<std::size_t>(i)];
    }
  }
}

void FitObjective::Evaluate(const Eigen::MatrixXd& particles, Eigen::VectorXd& values) {
  CheckInput(particles.rows() == kPoseCoefficientCount, "fit", "particles must have 42 rows");
  CheckInput(active_cameras() > 0, "fit", "Evaluate needs SetFrame first");
  values.setZero(particles.cols());
  ScoreData(particles, values);
  for (Eigen::Index i = 0; i < particles.cols(); ++i) {
    const PoseCoefficients pose = particles.col(i);
    values[i] += options_.prior_weight * BoundPenalty(pose) +
                 options_.interpenetration_weight * model_.InterpenetrationPenalty(pose, scale_);
    if (options_.temporal_weight > 0) values[i] += options_.temporal_weight * TemporalPenalty(pose);
  }
  evaluations_ += particles.cols();
}

FitObjectiveTerms FitObjective::EvaluateTerms(const PoseCoefficients& pose) {
  CheckInput(active_cameras() > 0, "fit", "EvaluateTerms needs SetFrame first");
  Eigen::VectorXd data = Eigen::VectorXd::Zero(1);
  ScoreData(Eigen::MatrixXd(pose), data);
  ++evaluations_;
  FitObjectiveTerms terms;
  terms.data = data[0];
  terms.prior = options_.prior_weight * BoundPenalty(pose);
  terms.interpenetration = options_.interpenetration_weight * model_.InterpenetrationPenalty(pose, scale_);
  terms.temporal = options_.temporal_weight * TemporalPenalty(pose);
  terms.total = terms.data + terms.prior + terms.interpenetration + terms.temporal;
  return terms;
}

}  // namespace handpose
