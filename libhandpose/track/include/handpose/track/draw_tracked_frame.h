// The picture `track --viz` writes for each frame, as the paper's Figure 14: the depth frame in grey
// with the forest's mask outlined, the ConvNet's heat maps laid over the crop window (the maximum over
// the 14 maps, colour-mapped), the fitted model drawn over it as shaded, half-transparent triangles,
// and the fitted keypoints as dots. For looking at, not for measuring.
#pragma once

#include <span>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "handpose/convnet/hand_crop.h"
#include "handpose/core/camera.h"
#include "handpose/core/joint_frames.h"

namespace handpose {

struct TrackedFrameOverlay {
  // The crop window and its heat maps (one heatmap_size^2 map after another); empty heatmaps: none.
  HandCrop crop;
  int heatmap_size = 18;
  std::span<const float> heatmaps;
  // The fitted keypoints, rows (u, v, d); none when empty.
  JointFrame keypoints;
  // The posed mesh in the camera frame (3 x V, mm) and its triangles (3 x T); none when empty.
  Eigen::Matrix3Xf mesh_positions;
  Eigen::Matrix3Xi triangles;
};

// depth: CV_16UC1 mm; mask: CV_8UC1 or empty. Returns 8-bit BGR of the depth's size.
cv::Mat DrawTrackedFrame(const cv::Mat& depth, const cv::Mat& mask, const CameraIntrinsics& camera,
                         const TrackedFrameOverlay& overlay);
// Several hands in one picture: mask the union of their masks, every overlay drawn.
cv::Mat DrawTrackedFrame(const cv::Mat& depth, const cv::Mat& mask, const CameraIntrinsics& camera,
                         std::span<const TrackedFrameOverlay> overlays);

}  // namespace handpose
