// Scores tracked poses against their frames without ground truth (depth_agreement.h): renders each
// pose's model depth at the camera's full resolution with the EGL depth renderer (on a GPU, or on the
// CPU through Mesa's llvmpipe where there is none) and measures how well it explains the frame's
// masked depth. The forearm stub is not drawn, since the mask ends at the wrist. It is an offline
// measurement (track --report): a render on llvmpipe takes a few milliseconds, outside the real-time
// frame.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core/mat.hpp>

#include "handpose/core/camera.h"
#include "handpose/ik/pose_record.h"
#include "handpose/model/hand_model.h"
#include "handpose/track/depth_agreement.h"

namespace handpose {

class DepthAgreementScorer {
 public:
  // model must outlive the scorer. Opens its own EGL context (render/egl_context.h); throws Error when
  // none can be made.
  DepthAgreementScorer(const HandModel& model, const CameraIntrinsics& camera, const DepthAgreementOptions& options = {});
  ~DepthAgreementScorer();
  DepthAgreementScorer(const DepthAgreementScorer&) = delete;
  DepthAgreementScorer& operator=(const DepthAgreementScorer&) = delete;

  // record's pose, scale and thickness against depth (CV_16UC1 mm) and mask (CV_8UC1), both of the
  // camera's size.
  // A record of the other side (PoseRecord::side) is drawn with the model's mirror image.
  DepthAgreement Score(const cv::Mat& depth, const cv::Mat& mask, const PoseRecord& record);
  // The model depth of the last Score (CV_32FC1 mm, 0 = no model).
  const cv::Mat& rendered() const;
  // What renders: GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)" without a GPU.
  const std::string& renderer() const;
  const DepthAgreementOptions& options() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace handpose
