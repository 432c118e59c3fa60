// A frame to fit, made by rendering a known pose of the default hand: depth, its hand mask and the
// half-resolution NYU camera it was seen with.
#pragma once

#include <opencv2/core.hpp>

#include "handpose/core/camera_presets.h"
#include "handpose/model/hand_model.h"
#include "handpose/render/depth_renderer.h"
#include "testing/small_camera.h"

namespace handpose::testing {

inline CameraIntrinsics HalfNyuCamera() { return SmallNyuCamera(2); }

inline PoseCoefficients TestHandPose() {
  PoseCoefficients pose = PoseCoefficients::Zero();
  pose[coeff::kPositionX] = 10;
  pose[coeff::kPositionY] = -20;
  pose[coeff::kPositionZ] = 550;
  pose[coeff::kOrientationX] = 0.2;
  pose[coeff::kOrientationZ] = 0.3;
  pose[coeff::FingerKnuckleMid(0)] = -0.9;
  pose[coeff::FingerKnuckleMid(1)] = -0.6;
  pose[coeff::FingerRootTheta(3)] = 0.15;
  pose[coeff::kThumbPhi] = 0.3;
  return pose;
}

// The hand without its forearm stub, as synth's masks (cut at the wrist) and the fitting see it.
inline DepthRendererOptions HandOnlyRendererOptions() {
  DepthRendererOptions options;
  options.hidden_joints = {"carpals"};
  return options;
}

struct RenderedFrame {
  cv::Mat depth;  // CV_16UC1 mm
  cv::Mat mask;   // CV_8UC1
};

inline RenderedFrame RenderFrame(DepthRenderer& renderer, const PoseCoefficients& pose, const CameraIntrinsics& camera) {
  const cv::Mat rendered = renderer.Render(pose, 1.0, camera);
  RenderedFrame frame;
  rendered.convertTo(frame.depth, CV_16UC1);
  frame.mask = rendered > 0;
  return frame;
}

}  // namespace handpose::testing
