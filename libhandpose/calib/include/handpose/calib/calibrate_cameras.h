// Extrinsic calibration of a depth-camera rig from depth views of a static scene (or of a known
// object standing in it): where cameras 2, 3, ... sit relative to camera 1, the reference.
//
// Each camera's static frames are fused (FuseDepthFrames), cropped to a depth range if asked and
// back-projected through its intrinsics: the reference camera's pixels every
// reference_pixel_stride, the calibrated camera's every pixel_stride (the source of ICP is the sparser
// cloud; the dense reference keeps the nearest-neighbour sampling error small). ICP
// (AlignPointClouds) then moves camera k's cloud onto camera 1's; the transform found is camera k's
// camera_to_reference.
//
// The start of ICP is the view's initial pose when given (a measured rig file, or the preset
// PivotRigPose(PresetRigYawDegrees(k), d)). Without one, a coarse search runs: ICP of
// search_iterations from every yaw of search_yaw_degrees about the vertical axis through a point
// pivot_distance_mm in front of camera 1, on every search_subsample-th source point; the start whose
// result has the largest fraction of source points within final_max_distance_mm of the reference
// cloud wins (ties: the lower RMS, then the earlier yaw), and the full ICP refines it. Starts whose
// ICP finds too few pairs are skipped; if all fail, the search fails. The search assumes the rig's
// cameras are turned about a roughly vertical axis and look at a common region, as NYU's do.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "handpose/calib/align_point_clouds.h"
#include "handpose/core/camera.h"

namespace handpose {

struct CalibrationView {
  // The camera (intrinsics and name; its camera_to_reference is not read).
  Camera camera;
  // One or more depth frames of the static scene, CV_16UC1 millimetres, the camera's image size.
  std::vector<cv::Mat> depth_frames;
  // Where ICP starts (camera_to_reference); empty: the coarse search. Ignored for the reference view.
  std::optional<Eigen::Isometry3d> initial;
};

struct CalibrationOptions {
  // Every pixel_stride-th pixel (in u and v) of the calibrated camera becomes a source point (>= 1).
  int pixel_stride = 4;
  // Every reference_pixel_stride-th pixel of the reference camera becomes a target point (>= 1).
  int reference_pixel_stride = 2;
  // Depth range kept in both views (mm); 0 means no limit on that side.
  double min_depth_mm = 0;
  double max_depth_mm = 0;
  // The coarse search (views without an initial pose): yaws tried (degrees, about the vertical axis
  // through the pivot), the pivot's distance in front of camera 1 (mm), ICP iterations a start, and
  // the source subsampling of the search runs (>= 1).
  std::vector<double> search_yaw_degrees = {-90, -75, -60, -45, -30, -15, 0, 15, 30, 45, 60, 75, 90};
  double pivot_distance_mm = 700;
  int search_iterations = 20;
  int search_subsample = 4;
  // The refinement.
  IcpOptions icp;

  // Throws Error naming the first field out of range.
  void Check() const;
};

struct CameraCalibration {
  // The calibrated camera: the view's camera with camera_to_reference set.
  Camera camera;
  // ICP's figures of the final refinement.
  IcpStatistics icp;
  // The pose ICP refined from: the view's initial pose, or the winning start of the search.
  Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
  // Whether the coarse search chose the start, and its yaw (degrees).
  bool searched = false;
  double search_yaw_degrees = 0;
  // From initial to the result: rotation angle of R_result R_initial^T (degrees) and the distance
  // between the two translations (mm).
  double rotation_change_degrees = 0;
  double translation_change_mm = 0;
  // Points of the two clouds (source: this camera's, reference: camera 1's).
  std::int64_t source_points = 0;
  std::int64_t reference_points = 0;
};

// Calibrates every view of cameras relative to reference. Throws Error (naming the camera) for
// invalid options, frames of the wrong type or size, views left with no points, and ICP failures.
std::vector<CameraCalibration> CalibrateCameras(const CalibrationView& reference,
                                                const std::vector<CalibrationView>& cameras,
                                                const CalibrationOptions& options = {});

}  // namespace handpose
