// Colour frames of a synthetic scene whose hand is painted red, as the paper's capture sessions were,
// to test label making from colour (forest/label_hand_from_color.h) against exact ground truth.
//
// Surfaces take their colour from what they are: the hand the paint's colour, the arm (the surface
// continuous in depth with the hand, not farther than arm_depth_extent_mm behind it) skin, the rest a
// patchwork of random colours whose hues keep away from red, with one red-ish distractor disc on the
// far background. Everything is shaded (ambient plus Lambert from a light at the camera) and noisy.
//
// The colour camera is not the depth camera: it sits baseline_mm beside it along x, its focal length
// is focal_scale times the depth camera's, and the colour image is "registered" to depth the way a
// quick calibration does it, by one mapping that assumes every point lies at registration_depth_mm
// and the nominal focal length, plus an offset. A point at depth d then lands at
//   u' = cx + s (u - cx) + fx b (1 / D0 - s / d) + offset_u,   v' = cy + s (v - cy) + offset_v,
// a depth-dependent parallax (hand and background shift by different amounts) and a slight scale.
// The image is forward-warped with a z-buffer; a run of holes (a disocclusion) takes the farther of
// its two ends.
#pragma once

#include <opencv2/core/mat.hpp>

#include "handpose/core/camera.h"
#include "handpose/core/random.h"

namespace handpose {

struct ColorFrameOptions {
  // The hands' paint and the arm's skin, 8-bit R, G, B.
  cv::Vec3b paint_rgb{200, 30, 30};
  cv::Vec3b skin_rgb{224, 172, 140};
  // Share of full brightness lit from everywhere; the rest follows the surface's angle to the camera.
  double ambient = 0.35;
  // Gaussian colour noise, one sigma per channel (8-bit levels).
  double noise_sigma = 5;
  // The background patchwork: cells across and down, and how far (degrees) their hues keep from red.
  int background_cells_x = 6;
  int background_cells_y = 4;
  double red_exclusion_deg = 45;
  // A red-ish disc on a background surface at least distractor_depth_offset_mm behind the hand's
  // farthest point, of radius distractor_radius (a fraction of the image width).
  bool distractor = true;
  double distractor_depth_offset_mm = 500;
  double distractor_radius = 1.0 / 24;
  // The arm: grown from the hand across depth steps under arm_depth_step_mm, no farther back than
  // arm_depth_extent_mm behind the hand's farthest point.
  double arm_depth_step_mm = 30;
  double arm_depth_extent_mm = 250;
  // The colour camera and its approximate registration (see above); baseline 0, focal_scale 1 and no
  // offset give a colour image aligned with depth.
  double baseline_mm = 25;
  double focal_scale = 1.015;
  double registration_depth_mm = 800;
  cv::Point2d registration_offset_px{3, -2};

  // A colour camera at the depth camera's place (no misalignment).
  static ColorFrameOptions Aligned();
  void Check() const;
};

// depth: CV_32FC1 or CV_16UC1, true depth in mm (0 = nothing there); hand_mask: CV_8UC1 of the same
// size, non-zero = hand; camera: the depth camera (its size the images'). Returns CV_8UC3 in R, G, B
// order, registered (approximately, per the options) to the depth image. Draws from rng.
cv::Mat RenderColorFrame(const cv::Mat& depth, const cv::Mat& hand_mask, const CameraIntrinsics& camera,
                         const ColorFrameOptions& options, Rng& rng);

}  // namespace handpose
