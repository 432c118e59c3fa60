#include "handpose/calib/calibrate_cameras.h"

#include <cmath>
#include <numbers>
#include <string>

#include "handpose/calib/estimate_normals.h"
#include "handpose/calib/fuse_depth_frames.h"
#include "handpose/calib/pivot_rig_pose.h"
#include "handpose/calib/point_kd_tree.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

std::string ViewName(const CalibrationView& view) {
  return view.camera.name.empty() ? std::string("camera") : view.camera.name;
}

// The fused frames of view back-projected, every stride-th pixel, within the depth range.
std::vector<Eigen::Vector3d> ViewCloud(const CalibrationView& view, int stride, const CalibrationOptions& options) {
  const std::string context = "CalibrateCameras: " + ViewName(view);
  view.camera.intrinsics.Check();
  CheckInput(!view.depth_frames.empty(), context, "no depth frames");
  const CameraIntrinsics& k = view.camera.intrinsics;
  for (std::size_t i = 0; i < view.depth_frames.size(); ++i) {
    const cv::Mat& frame = view.depth_frames[i];
    CheckInput(frame.type() == CV_16UC1, context, "frame " + std::to_string(i + 1) + " is not CV_16UC1 depth");
    CheckInput(frame.cols == k.width && frame.rows == k.height, context,
               "frame " + std::to_string(i + 1) + " is " + std::to_string(frame.cols) + "x" +
                   std::to_string(frame.rows) + ", the camera's images are " + std::to_string(k.width) + "x" +
                   std::to_string(k.height));
  }
  const cv::Mat depth = FuseDepthFrames(view.depth_frames);
  std::vector<Eigen::Vector3d> points;
  for (int v = 0; v < depth.rows; v += stride) {
    for (int u = 0; u < depth.cols; u += stride) {
      const double d = depth.at<std::uint16_t>(v, u);
      if (d <= 0 || (options.min_depth_mm > 0 && d < options.min_depth_mm) ||
          (options.max_depth_mm > 0 && d > options.max_depth_mm)) {
        continue;
      }
      points.push_back(UvdToXyz(k, Eigen::Vector3d(u, v, d)));
    }
  }
  CheckInput(static_cast<int>(points.size()) >= options.icp.min_pairs, context,
             "only " + std::to_string(points.size()) + " depth readings in range (at least " +
                 std::to_string(options.icp.min_pairs) + " needed)");
  return points;
}

double RotationDegreesBetween(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle() * 180 / std::numbers::pi;
}

}  // namespace

void CalibrationOptions::Check() const {
  constexpr const char* kContext = "CalibrationOptions";
  CheckInput(pixel_stride >= 1, kContext, "pixel_stride must be at least 1");
  CheckInput(reference_pixel_stride >= 1, kContext, "reference_pixel_stride must be at least 1");
  CheckInput(std::isfinite(min_depth_mm) && min_depth_mm >= 0, kContext, "min_depth_mm must be non-negative");
  CheckInput(std::isfinite(max_depth_mm) && max_depth_mm >= 0, kContext, "max_depth_mm must be non-negative");
  CheckInput(max_depth_mm == 0 || max_depth_mm > min_depth_mm, kContext, "max_depth_mm must exceed min_depth_mm");
  CheckInput(!search_yaw_degrees.empty(), kContext, "search_yaw_degrees is empty");
  for (const double yaw : search_yaw_degrees) {
    CheckInput(std::isfinite(yaw), kContext, "search_yaw_degrees holds a non-finite angle");
  }
  CheckInput(std::isfinite(pivot_distance_mm), kContext, "pivot_distance_mm must be finite");
  CheckInput(search_iterations >= 1, kContext, "search_iterations must be at least 1");
  CheckInput(search_subsample >= 1, kContext, "search_subsample must be at least 1");
  icp.Check();
}

std::vector<CameraCalibration> CalibrateCameras(const CalibrationView& reference,
                                                const std::vector<CalibrationView>& cameras,
                                                const CalibrationOptions& options) {
  options.Check();
  const PointKdTree target(ViewCloud(reference, options.reference_pixel_stride, options));
  const std::vector<Eigen::Vector3d> normals =
      options.icp.method != IcpMethod::kPointToPoint ? EstimateNormals(target, 10, options.icp.num_threads)
                                                     : std::vector<Eigen::Vector3d>();
  std::vector<CameraCalibration> results;
  for (const CalibrationView& view : cameras) {
    const std::string name = ViewName(view);
    const std::vector<Eigen::Vector3d> source = ViewCloud(view, options.pixel_stride, options);
    CameraCalibration calibration;
    calibration.source_points = static_cast<std::int64_t>(source.size());
    calibration.reference_points = target.size();
    try {
      if (view.initial) {
        CheckInput(view.initial->matrix().allFinite(), "CalibrateCameras: " + name, "the initial pose is not finite");
        calibration.initial = *view.initial;
      } else {
        std::vector<Eigen::Vector3d> sparse;
        for (std::size_t i = 0; i < source.size(); i += static_cast<std::size_t>(options.search_subsample)) {
          sparse.push_back(source[i]);
        }
        IcpOptions search = options.icp;
        search.max_iterations = options.search_iterations;
        search.min_pairs = std::min<int>(search.min_pairs, static_cast<int>(sparse.size()));
        bool found = false;
        double best_fraction = -1, best_rms = 0;
        for (const double yaw : options.search_yaw_degrees) {
          const Eigen::Isometry3d start = PivotRigPose(yaw, options.pivot_distance_mm);
          IcpResult trial;
          try {
            trial = AlignPointClouds(sparse, target, normals, start, search);
          } catch (const Error&) {
            continue;  // too few pairs from this start
          }
          const double fraction = trial.statistics.inlier_fraction;
          if (!found || fraction > best_fraction || (fraction == best_fraction && trial.statistics.rms_mm < best_rms)) {
            found = true;
            best_fraction = fraction;
            best_rms = trial.statistics.rms_mm;
            calibration.initial = trial.source_to_target;
            calibration.search_yaw_degrees = yaw;
          }
        }
        CheckInput(found, "CalibrateCameras: " + name,
                   "the coarse search found no start whose view overlaps the reference camera's; give an initial rig");
        calibration.searched = true;
      }
      const IcpResult refined = AlignPointClouds(source, target, normals, calibration.initial, options.icp);
      calibration.icp = refined.statistics;
      calibration.camera = view.camera;
      calibration.camera.camera_to_reference = refined.source_to_target;
    } catch (const Error& e) {
      throw Error("CalibrateCameras: " + name + ": " + e.what());
    }
    calibration.rotation_change_degrees = RotationDegreesBetween(calibration.camera.camera_to_reference, calibration.initial);
    calibration.translation_change_mm =
        (calibration.camera.camera_to_reference.translation() - calibration.initial.translation()).norm();
    results.push_back(std::move(calibration));
  }
  return results;
}

}  // namespace handpose
