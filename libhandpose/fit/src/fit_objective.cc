#include "handpose/fit/fit_objective.h"

#include <algorithm>
#include <memory>
#include <span>

#include "handpose/core/error.h"
#include "handpose/core/parallel_for.h"
#include "handpose/fit/mask_observed_depth.h"
#include "handpose/model/decimate_skinned_mesh.h"
#include "handpose/model/pose_coefficients.h"
#include "handpose/render/render_thread.h"

namespace handpose {

// Tiles a render pass holds (the swarm of the paper).
constexpr int kPosesPerPass = 64;
// Fewest poses a render thread is given: a share's fixed cost (a pass, a read-back, a wake-up)
// outweighs a second core below this. Nelder-Mead's few poses a step stay on the caller's thread.
constexpr int kMinPosesPerThread = 8;

struct FitObjective::CameraState {
  TileLayout layout;
  bool active = false;
  // Image pixels a tile pixel stands for, divided by the hand pixels: turns a tile's sum into a
  // mean error per hand pixel.
  double normaliser = 0;
};

struct FitObjective::RenderWorker {
  std::unique_ptr<RenderThread> thread;                   // null: the caller's thread
  std::vector<std::unique_ptr<DepthRenderer>> renderers;  // one a camera, in this thread's context
  std::vector<std::vector<float>> sums;                   // per camera, per pose of the share
  int first = 0;                                          // the share: batch_[first, first + count)
  int count = 0;
  std::function<void(const EglContext&)> job;             // RenderShare(*this), posted once a pass
};

void FitObjectiveOptions::Check() const {
  CheckInput(clamp_mm > 0, "FitObjectiveOptions", "clamp_mm must be positive");
  CheckInput(tile_size >= 8 && tile_size <= 512, "FitObjectiveOptions", "tile_size must lie in [8, 512]");
  CheckInput(triangles >= 0 && single_camera_triangles >= 0, "FitObjectiveOptions", "triangles must be >= 0");
  CheckInput(region_margin >= 0 && mask_margin_mm >= 0, "FitObjectiveOptions", "margins must be >= 0");
  CheckInput(data_weight > 0 && prior_weight >= 0 && interpenetration_weight >= 0 &&
                 single_view_interpenetration_weight >= 0 && temporal_weight >= 0, "FitObjectiveOptions",
             "data_weight must be positive, the other weights >= 0");
  CheckInput(render_threads >= 0 && render_threads <= kPosesPerPass / kMinPosesPerThread, "FitObjectiveOptions",
             "render_threads must lie in [0, " + std::to_string(kPosesPerPass / kMinPosesPerThread) + "]");
}

FitObjective::FitObjective(const EglContext& context, const HandModel& model, std::vector<Camera> cameras,
                           const FitObjectiveOptions& options)
    : base_(model), cameras_(std::move(cameras)), options_(options), batch_(kPosesPerPass, PoseCoefficients::Zero()) {
  options_.Check();
  CheckInput(!cameras_.empty() && cameras_.size() <= 3, "fit", "1 to 3 cameras are needed");
  // The renderers' 4-influence mesh, decimated here once rather than by each renderer.
  SkinnedMesh drawn = LimitInfluences(base_.mesh(), kRendererInfluences);
  const int triangles = cameras_.size() == 1 ? options_.single_camera_triangles : options_.triangles;
  if (triangles > 0 && triangles < drawn.triangle_count()) drawn = DecimateSkinnedMesh(drawn, {triangles, 60});
  render_base_ = std::make_unique<HandModel>(std::move(drawn), base_.keypoints(), base_.source());
  shaped_ = std::make_unique<HandModel>(ApplyHandShape(base_, shape_));
  render_shaped_ = std::make_unique<HandModel>(ApplyHandShape(*render_base_, shape_));
  DepthRendererOptions render_options;
  render_options.max_poses = kPosesPerPass;
  if (options_.hide_forearm) render_options.hidden_joints = {kForearmJointName};
  for (const Camera& camera : cameras_) {
    camera.intrinsics.Check();
    CameraState state;
    state.layout.camera = camera.intrinsics;
    state.layout.camera_from_model = camera.camera_to_reference.inverse();
    state.layout.tile_width = state.layout.tile_height = options_.tile_size;
    state.layout.tiles_per_row = 8;
    states_.push_back(state);
  }
  // On a GPU one thread keeps the GPU busy; a software rasteriser draws on as many as it is given.
  const std::string& renderer_name = context.renderer();
  const bool software = renderer_name.find("llvmpipe") != std::string::npos || renderer_name.find("softpipe") != std::string::npos;
  const int threads = options_.render_threads > 0 ? options_.render_threads
                      : software ? std::min(ResolveThreadCount(0), kPosesPerPass / kMinPosesPerThread) : 1;
  for (int w = 0; w < threads; ++w) {
    auto worker = std::make_unique<RenderWorker>();
    RenderWorker* raw = worker.get();
    raw->sums.resize(cameras_.size());
    const std::function<void(const EglContext&)> make_renderers = [&](const EglContext& worker_context) {
      for (std::size_t k = 0; k < cameras_.size(); ++k) {
        raw->renderers.push_back(std::make_unique<DepthRenderer>(worker_context, *render_shaped_, render_options));
      }
    };
    if (w == 0) {
      make_renderers(context);
    } else {
      raw->thread = std::make_unique<RenderThread>(context);
      raw->thread->Run(make_renderers);
    }
    raw->job = [this, raw](const EglContext&) { RenderShare(*raw); };
    workers_.push_back(std::move(worker));
  }
}

FitObjective::~FitObjective() {
  // A worker's GL objects belong to its thread's context: they go on that thread.
  for (std::unique_ptr<RenderWorker>& worker : workers_) {
    if (worker->thread == nullptr) continue;
    try {
      worker->thread->Run([&worker](const EglContext&) { worker->renderers.clear(); });
    } catch (...) {
      // Nothing to be done in a destructor: the context goes with the thread.
    }
  }
}

void FitObjective::SetShape(const HandShape& shape) {
  shape.Check();
  if (shape.finger_lengths.factor == shape_.finger_lengths.factor && shape.thickness_offset_mm == shape_.thickness_offset_mm) {
    shape_.scale = shape.scale;  // the scale is a rendering argument: no new mesh
    return;
  }
  auto shaped = std::make_unique<HandModel>(ApplyHandShape(base_, shape));
  auto render_shaped = std::make_unique<HandModel>(ApplyHandShape(*render_base_, shape));
  for (const std::unique_ptr<RenderWorker>& worker : workers_) {
    const auto set_model = [&] {
      for (const std::unique_ptr<DepthRenderer>& renderer : worker->renderers) renderer->SetModel(*render_shaped);
    };
    if (worker->thread == nullptr) {
      set_model();
    } else {
      worker->thread->Run([&](const EglContext&) { set_model(); });
    }
  }
  shaped_ = std::move(shaped);
  render_shaped_ = std::move(render_shaped);
  shape_ = shape;
}

void FitObjective::SetFrame(const std::vector<cv::Mat>& depth, const std::vector<cv::Mat>& hand_masks) {
  SetFrame(ObserveFrame(depth, hand_masks));
}

std::vector<ObservedHand> FitObjective::ObserveFrame(const std::vector<cv::Mat>& depth,
                                                     const std::vector<cv::Mat>& hand_masks) const {
  CheckInput(depth.size() == cameras_.size() && hand_masks.size() == cameras_.size(), "fit",
             "one depth image and one hand mask per camera are needed");
  std::vector<ObservedHand> observed;
  for (std::size_t k = 0; k < cameras_.size(); ++k) {
    const CameraIntrinsics& intrinsics = cameras_[k].intrinsics;
    CheckInput(depth[k].cols == intrinsics.width && depth[k].rows == intrinsics.height, "fit",
               "camera " + std::to_string(k + 1) + ": the depth image is " + std::to_string(depth[k].cols) + "x" +
                   std::to_string(depth[k].rows) + ", the camera " + std::to_string(intrinsics.width) + "x" +
                   std::to_string(intrinsics.height));
    observed.push_back(MaskObservedDepth(depth[k], hand_masks[k], intrinsics, options_.mask_margin_mm, options_.region_margin));
  }
  return observed;
}

void FitObjective::SetFrame(const std::vector<ObservedHand>& observed) {
  CheckInput(observed.size() == cameras_.size(), "fit", "one observed view per camera is needed");
  int active = 0;
  for (std::size_t k = 0; k < cameras_.size(); ++k) {
    const ObservedHand& view = observed[k];
    CheckInput(view.depth.cols == cameras_[k].intrinsics.width && view.depth.rows == cameras_[k].intrinsics.height, "fit",
               "camera " + std::to_string(k + 1) + ": the observed view does not have the camera's size");
    CameraState& state = states_[k];
    state.active = view.hand_pixels > 0 && !view.region.empty();
    if (!state.active) continue;
    ++active;
    state.layout.region = view.region;
    for (const std::unique_ptr<RenderWorker>& worker : workers_) {
      if (worker->thread == nullptr) continue;
      worker->thread->Run([&](const EglContext&) { worker->renderers[k]->SetObservedDepth(view.depth); });
    }
    workers_.front()->renderers[k]->SetObservedDepth(view.depth);
    const double pixel_area = static_cast<double>(view.region.area()) / (options_.tile_size * options_.tile_size);
    state.normaliser = pixel_area / view.hand_pixels;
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

void FitObjective::RenderShare(RenderWorker& worker) {
  if (worker.count <= 0) return;
  const std::span<const PoseCoefficients> share(batch_.data() + worker.first, static_cast<std::size_t>(worker.count));
  // Every camera's tiles are drawn before any is scored: on a software renderer the next camera's
  // vertex work on this thread then overlaps the previous camera's rasterisation on the others.
  for (std::size_t k = 0; k < states_.size(); ++k) {
    if (!states_[k].active) continue;
    TileLayout layout = states_[k].layout;
    layout.first_tile = worker.first;
    layout.tile_count = batch_size_;
    worker.renderers[k]->RenderTiles(share, shape_.scale, layout);
  }
  for (std::size_t k = 0; k < states_.size(); ++k) {
    if (states_[k].active) worker.renderers[k]->ScoreTiles(options_.clamp_mm, worker.sums[k]);
  }
}

void FitObjective::ScoreData(const Eigen::MatrixXd& particles, Eigen::VectorXd& values) {
  const auto count = static_cast<int>(particles.cols());
  for (int first = 0; first < count; first += kPosesPerPass) {
    const int n = std::min(kPosesPerPass, count - first);
    for (int i = 0; i < n; ++i) batch_[static_cast<std::size_t>(i)] = particles.col(first + i);
    batch_size_ = n;
    const int used = std::clamp(n / kMinPosesPerThread, 1, static_cast<int>(workers_.size()));
    const int share = (n + used - 1) / used;
    for (int w = 0; w < used; ++w) {
      workers_[static_cast<std::size_t>(w)]->first = w * share;
      workers_[static_cast<std::size_t>(w)]->count = std::min(share, n - w * share);
    }
    for (int w = 1; w < used; ++w) workers_[static_cast<std::size_t>(w)]->thread->Post(workers_[static_cast<std::size_t>(w)]->job);
    std::exception_ptr failure;
    try {
      RenderShare(*workers_.front());
    } catch (...) {
      failure = std::current_exception();
    }
    // Every posted share is waited for, even after a failure: batch_ must outlive them.
    for (int w = 1; w < used; ++w) {
      try {
        workers_[static_cast<std::size_t>(w)]->thread->Wait();
      } catch (...) {
        if (!failure) failure = std::current_exception();
      }
    }
    if (failure) std::rethrow_exception(failure);
    for (std::size_t k = 0; k < states_.size(); ++k) {
      if (!states_[k].active) continue;
      const double weight = options_.data_weight * states_[k].normaliser;
      for (int w = 0; w < used; ++w) {
        const RenderWorker& worker = *workers_[static_cast<std::size_t>(w)];
        for (int i = 0; i < worker.count; ++i) values[first + worker.first + i] += weight * worker.sums[k][static_cast<std::size_t>(i)];
      }
    }
  }
}

double FitObjective::interpenetration_weight() const {
  return active_cameras() == 1 ? options_.single_view_interpenetration_weight : options_.interpenetration_weight;
}

void FitObjective::Evaluate(const Eigen::MatrixXd& particles, Eigen::VectorXd& values) {
  CheckInput(particles.rows() == kPoseCoefficientCount, "fit", "particles must have 42 rows");
  CheckInput(active_cameras() > 0, "fit", "Evaluate needs SetFrame first");
  values.setZero(particles.cols());
  ScoreData(particles, values);
  const double interpenetration = interpenetration_weight();
  for (Eigen::Index i = 0; i < particles.cols(); ++i) {
    const PoseCoefficients pose = particles.col(i);
    values[i] += options_.prior_weight * BoundPenalty(pose) +
                 interpenetration * shaped_->InterpenetrationPenalty(pose, shape_.scale);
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
  terms.interpenetration = interpenetration_weight() * shaped_->InterpenetrationPenalty(pose, shape_.scale);
  terms.temporal = options_.temporal_weight * TemporalPenalty(pose);
  terms.total = terms.data + terms.prior + terms.interpenetration + terms.temporal;
  return terms;
}

}  // namespace handpose
