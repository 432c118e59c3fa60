// What a structured-light depth camera (PrimeSense, Kinect v1) does to the true depth of a scene:
// depth comes from disparity against a projector a baseline beside the camera, so it is quantised in
// disparity (steps growing with z^2), noisy (sigma growing with z^2), missing where the projector's
// pattern cannot reach (occlusion shadows), at silhouette edges and on grazing surfaces, and
// sometimes on small surfaces such as fingertips.
#pragma once

#include <opencv2/core/mat.hpp>

#include "handpose/core/camera.h"
#include "handpose/core/random.h"

namespace handpose {

struct SensorModelOptions {
  // Projector baseline along +x (mm); the shadows fall on the far side of objects.
  double baseline_mm = 75;
  // Disparity quantisation (pixels); PrimeSense reports 1/8 pixel.
  double disparity_step_px = 0.125;
  // Depth noise at 1 m (mm, one sigma); it grows with z^2.
  double noise_at_1m_mm = 1.5;
  // Probability that a pixel next to a depth jump of more than edge_jump_mm reads nothing.
  double edge_dropout = 0.5;
  double edge_jump_mm = 25;
  // Small surfaces: a structured-light camera matches a window of the projected pattern, so a surface
  // narrower than about that window in the image (a fingertip, a far finger) often reads nothing.
  // Pixels of surfaces narrower than thin_width_px (between depth jumps) drop with thin_dropout.
  double thin_width_px = 5;
  double thin_dropout = 0.6;
  // Surfaces seen at more than this angle from the view direction read nothing (degrees).
  double grazing_angle_degrees = 78;
  // Readings beyond this range are dropped (mm).
  double max_range_mm = 4000;
  // Set every background (non-hand) pixel to 0, as NYU's cropped training frames are not but some
  // datasets are.
  bool zero_background = false;

  void Check() const;
};

// depth: CV_32FC1 true depth (mm, 0 = nothing). projector_shadow: CV_8UC1, non-zero where the
// projector cannot see the point (or empty: no shadows). hand_mask: CV_8UC1 (used by zero_background;
// may be empty). Returns CV_16UC1 millimetres as the sensor would report them.
cv::Mat ApplySensorModel(const cv::Mat& depth, const cv::Mat& projector_shadow, const cv::Mat& hand_mask,
                         const CameraIntrinsics& camera, const SensorModelOptions& options, Rng& rng);

// Where a projector at +baseline along x cannot see the points of depth: projects every pixel into
// the projector's image and compares with the projector's own depth map of the scene.
cv::Mat ProjectorShadow(const cv::Mat& depth, const cv::Mat& projector_depth, const CameraIntrinsics& camera,
                        double baseline_mm);

}  // namespace handpose
