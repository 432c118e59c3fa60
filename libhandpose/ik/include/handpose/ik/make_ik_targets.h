// From the ConvNet's keypoint estimates to IK targets (paper section 6). The heat-map peak fit (the
// convnet module) gives each keypoint a sub-pixel position in its heat map and a confidence; here that
// position is mapped into the full (e.g. 640 x 480) image through the crop the heat maps were made
// from (HandCrop::GridToImage, convnet/hand_crop.h), and the depth there is looked up robustly: the median of the valid readings in a small window
// (5 x 5 by default) that lie inside the hand's depth band (reading within band_mm of the hand's
// depth), so that a keypoint on the silhouette does not take the background's depth; given the
// hand's mask, only the readings on the hand count (a keypoint a few pixels beside a thin finger
// would otherwise take the depth of whatever lies behind it, within the band). The keypoints
// are joint centres, inside the finger or palm, so the target depth is that surface depth plus
// surface_offset_mm, and optionally plus a share of the keypoint's sphere radius: a fingertip's joint
// lies a few mm behind the skin, the wrist's about 20 (hand_keypoints.h has the radii). A keypoint
// with too few such readings becomes a 2D target (u, v only).
#pragma once

#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "handpose/core/camera.h"
#include "handpose/ik/ik_target.h"

namespace handpose {

// A keypoint estimate in image pixels with its confidence.
struct KeypointObservation {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  double confidence = 1.0;
};

struct DepthLookupOptions {
  // Side of the square window around the rounded (u, v), odd, >= 1.
  int window = 5;
  // Readings further than this from the hand's depth (mm) are ignored; 0 or less: no band.
  double band_mm = 150;
  // Fewest valid readings in the window for a depth; fewer gives a 2D target. >= 1.
  int min_readings = 3;
  // Added to the surface depth to make the keypoint's target depth (mm). On synthetic frames a joint
  // lies a median 4-20 mm (fingertips to the wrist's base) behind the skin seen at its image position;
  // 10 fitted best on a tuning sequence (docs/results.md, "Tracking").
  double surface_offset_mm = 10;
  // Plus this times the keypoint's sphere radius (mm, at the user's scale), where the caller gives the
  // radii: the joint's depth behind the skin grows with the part's thickness. 0: surface_offset_mm
  // alone, the same for every keypoint. >= 0.
  double radius_offset_factor = 0;
  // Whether the tracker passes the cleaned hand mask to the look-up (only the hand's readings count).
  bool in_mask = false;

  void Check() const;
};

// The median (mm) of the valid readings (non-zero, within the band around hand_depth_mm when that and
// band_mm are > 0, and where mask is non-zero when it is given) in the window around uv of a CV_16UC1
// depth image in the camera's raw units, or nullopt when there are fewer than min_readings. mask is
// empty or CV_8UC1 of the depth's size. Allocates nothing.
std::optional<double> LookUpDepth(const cv::Mat& depth, const CameraIntrinsics& camera, const Eigen::Vector2d& uv,
                                  double hand_depth_mm, const DepthLookupOptions& options = {},
                                  const cv::Mat& mask = cv::Mat());

// One target per observation (keypoints[i] is the model keypoint of observations[i]): 3D where
// LookUpDepth finds a depth (plus surface_offset_mm, plus radius_offset_factor times radii_mm[i] when
// radii are given), 2D otherwise (always 2D when depth is empty). targets is resized to the
// observations' count and reused, so a caller that keeps it allocates nothing per frame. mask, when
// given, restricts the look-up as in LookUpDepth. Throws Error on mismatched sizes (radii_mm is empty
// or one a keypoint), a non-finite observation, a negative confidence or a mask of the wrong size or
// type.
void MakeIkTargets(const std::vector<int>& keypoints, const std::vector<KeypointObservation>& observations,
                   const cv::Mat& depth, const CameraIntrinsics& camera, double hand_depth_mm,
                   const DepthLookupOptions& options, std::vector<IkTarget>& targets,
                   const cv::Mat& mask = cv::Mat(), std::span<const double> radii_mm = {});

}  // namespace handpose
