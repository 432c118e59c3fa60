#include "handpose/track/depth_agreement_scorer.h"

#include <optional>

#include "handpose/model/mirror_hand_model.h"
#include "handpose/model/thicken_hand_mesh.h"
#include "handpose/render/depth_renderer.h"
#include "handpose/render/egl_context.h"

namespace handpose {
namespace {

// The forearm stub of handpose's and LibHand's rigs.
constexpr const char* kForearmJoint = "carpals";

DepthRendererOptions HandOnly(const HandModel& model) {
  DepthRendererOptions options = FullFrameRendererOptions();
  if (model.mesh().skeleton.Find(kForearmJoint) >= 0) options.hidden_joints = {kForearmJoint};
  return options;
}

}  // namespace

struct DepthAgreementScorer::State {
  State(const HandModel& model, const CameraIntrinsics& intrinsics, const DepthAgreementOptions& agreement)
      : model(model),
        mirrored(MirrorHandModel(model)),
        renderer(context, model, HandOnly(model)),
        side(model.side()),
        camera(intrinsics),
        options(agreement) {}
  const HandModel& model;
  const HandModel mirrored;  // the other side's
  EglContext context;
  DepthRenderer renderer;
  // The model the renderer draws when a record's thickness is not 0, and the side and thickness drawn.
  std::optional<HandModel> thickened;
  HandSide side;
  double thickness_mm = 0;
  CameraIntrinsics camera;
  DepthAgreementOptions options;
  cv::Mat rendered;
};

DepthAgreementScorer::DepthAgreementScorer(const HandModel& model, const CameraIntrinsics& camera,
                                           const DepthAgreementOptions& options) {
  options.Check();
  state_ = std::make_unique<State>(model, camera, options);
}

DepthAgreementScorer::~DepthAgreementScorer() = default;

DepthAgreement DepthAgreementScorer::Score(const cv::Mat& depth, const cv::Mat& mask, const PoseRecord& record) {
  state_->context.MakeCurrent();
  if (record.thickness_mm != state_->thickness_mm || record.side != state_->side) {  // one vertex upload
    const HandModel& base = record.side == state_->model.side() ? state_->model : state_->mirrored;
    if (record.thickness_mm == 0) {
      state_->renderer.SetModel(base);
    } else {
      state_->thickened.reset();  // the renderer points at it, but draws only after SetModel below
      state_->thickened.emplace(ThickenHandMesh(base, record.thickness_mm));
      state_->renderer.SetModel(*state_->thickened);
    }
    state_->thickness_mm = record.thickness_mm;
    state_->side = record.side;
  }
  state_->rendered = state_->renderer.Render(record.coefficients, record.scale, state_->camera);
  return MeasureDepthAgreement(depth, mask, state_->rendered, state_->options);
}

const cv::Mat& DepthAgreementScorer::rendered() const { return state_->rendered; }
const std::string& DepthAgreementScorer::renderer() const { return state_->context.renderer(); }
const DepthAgreementOptions& DepthAgreementScorer::options() const { return state_->options; }

}  // namespace handpose
