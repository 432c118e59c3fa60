// calibrate: extrinsics of cameras 2, 3 of a depth rig relative to camera 1, from depth frames of a
// static scene (or a known object standing in it), by ICP (handpose/calib/calibrate_cameras.h).
//   calibrate --data DIR --out cameras.json [--cameras 2|3] [--frames 1,2,...] [--camera nyu|FILE]
//             [--init cameras.json | --pivot MM] [--report report.json] [--stride 2]
//             [--min-depth MM] [--max-depth MM] [--method projected|point-to-point|point-to-plane]
// Reads depth_<k>_<frame>.png (NYU layout) of every camera k and frame; all cameras share the
// intrinsics of --camera (an --init rig gives only the extrinsics, relative to its camera 1). ICP starts from camera k of the --init rig file, or from the preset rig
// (cameras 2 and 3 turned -45 / +45 degrees about the vertical axis through a point --pivot mm in
// front of camera 1), or else from the best of a coarse search over yaws about a point 700 mm ahead.
// Writes the rig file (camera 1 the reference) and, with --report, a JSON report (docs/formats.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "common/option_checks.h"
#include "common/output_checks.h"
#include "common/run_tool.h"
#include "handpose/calib/calibrate_cameras.h"
#include "handpose/calib/pivot_rig_pose.h"
#include "handpose/core/camera_file.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"

namespace {

std::vector<cv::Mat> ReadFrames(const std::filesystem::path& data, int camera, const std::vector<int>& frames,
                                const handpose::CameraIntrinsics& intrinsics) {
  std::vector<cv::Mat> depth;
  for (const int frame : frames) {
    const std::filesystem::path path = data / handpose::DatasetFrameFileName(handpose::FrameKind::kDepth, camera, frame);
    if (!std::filesystem::is_regular_file(path)) handpose::ThrowFileError(path, "missing depth frame");
    depth.push_back(handpose::ReadDepthPng(path, intrinsics));
  }
  return depth;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Calibrates the extrinsics of cameras 2-3 relative to camera 1 from depth frames of a static scene.",
               "calibrate"};
  std::string data, out, report_path, init_path, camera_name = "nyu";
  int cameras = 3;
  std::vector<int> frames = {1};
  std::optional<double> pivot_mm;
  std::string method = "projected";
  handpose::CalibrationOptions options;
  app.add_option("--data", data, "Dataset folder (depth_<k>_<frame>.png)")->required()->check(CLI::ExistingDirectory);
  app.add_option("--out", out, "Rig file to write (cameras.json)")->required();
  app.add_option("--cameras", cameras, "Cameras in the rig (2 or 3); cameras 2.. are calibrated")
      ->check(handpose::Count(2, 3))
      ->capture_default_str();
  app.add_option("--frames", frames, "Static frames to use, e.g. 1,2,3 (fused by per-pixel median)")
      ->delimiter(',')
      ->check(handpose::Count(1, handpose::kMaxFrames))
      ->capture_default_str();
  app.add_option("--camera", camera_name, "Camera preset or file: the intrinsics of every camera")->capture_default_str();
  auto* init = app.add_option("--init", init_path, "Initial rig file (cameras.json): ICP starts from its camera k")
                   ->check(CLI::ExistingFile);
  app.add_option("--pivot", pivot_mm, "Preset start: cameras 2/3 turned -45/+45 degrees about a point this far (mm) in front of camera 1")
      ->check(handpose::FiniteNonNegative())
      ->excludes(init);
  app.add_option("--report", report_path, "JSON report to write");
  app.add_option("--stride", options.pixel_stride, "Use every n-th pixel of cameras 2-3 (camera 1: every n/2-th)")
      ->check(handpose::Count(1, 1000))
      ->capture_default_str();
  app.add_option("--min-depth", options.min_depth_mm, "Ignore depth nearer than this (mm, 0: no limit)")
      ->check(handpose::FiniteNonNegative())
      ->capture_default_str();
  app.add_option("--max-depth", options.max_depth_mm, "Ignore depth farther than this (mm, 0: no limit)")
      ->check(handpose::FiniteNonNegative())
      ->capture_default_str();
  app.add_option("--method", method,
                 "ICP update: projected (Horn steps on tangent-plane feet), point-to-point (Horn), point-to-plane")
      ->check(CLI::IsMember({"projected", "point-to-point", "point-to-plane"}))
      ->capture_default_str();
  return handpose::RunTool(app, argc, argv, [&] {
    handpose::CheckOutputs({{"--out", out}, {"--report", report_path}},
                           {{"--data", data}, {"--init", init_path}, {"--camera", camera_name}});
    const auto start_time = std::chrono::steady_clock::now();
    if (method == "point-to-point") options.icp.method = handpose::IcpMethod::kPointToPoint;
    if (method == "point-to-plane") options.icp.method = handpose::IcpMethod::kPointToPlane;
    options.reference_pixel_stride = std::max(1, options.pixel_stride / 2);
    options.Check();
    const handpose::Camera base = handpose::LoadCamera(camera_name);
    std::vector<handpose::Camera> init_rig;
    if (!init_path.empty()) {
      init_rig = handpose::ReadCameraRigFile(init_path);
      if (static_cast<int>(init_rig.size()) < cameras) {
        handpose::ThrowFileError(init_path, "holds " + std::to_string(init_rig.size()) + " camera(s); camera " +
                                                std::to_string(init_rig.size() + 1) + " is missing");
      }
    }
    const auto view_of = [&](int k) {
      handpose::CalibrationView view;
      view.camera = base;
      view.camera.name = "camera" + std::to_string(k);
      view.camera.camera_to_reference = Eigen::Isometry3d::Identity();
      view.depth_frames = ReadFrames(data, k, frames, base.intrinsics);
      if (!init_rig.empty()) {
        // Relative to the init rig's camera 1, which need not be the identity.
        view.initial = init_rig[0].camera_to_reference.inverse() * init_rig[static_cast<std::size_t>(k - 1)].camera_to_reference;
      } else if (pivot_mm) {
        view.initial = handpose::PivotRigPose(handpose::PresetRigYawDegrees(k), *pivot_mm);
      }
      return view;
    };
    const handpose::CalibrationView reference = view_of(1);
    std::vector<handpose::CalibrationView> views;
    for (int k = 2; k <= cameras; ++k) views.push_back(view_of(k));
    const std::vector<handpose::CameraCalibration> calibrations = handpose::CalibrateCameras(reference, views, options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();

    std::vector<handpose::Camera> rig = {reference.camera};
    nlohmann::json report = {{"format", "handpose-calibration"}, {"version", 1}, {"data", data}, {"frames", frames},
                             {"method", method}, {"seconds", seconds},
                             {"cameras", nlohmann::json::array()}};
    for (std::size_t i = 0; i < calibrations.size(); ++i) {
      const handpose::CameraCalibration& c = calibrations[i];
      rig.push_back(c.camera);
      const std::string start = !init_rig.empty() ? "init" : (pivot_mm ? "preset" : "search");
      nlohmann::json entry = {{"camera", static_cast<int>(i) + 2},
                              {"start", start},
                              {"rms_mm", c.icp.rms_mm},
                              {"inlier_fraction", c.icp.inlier_fraction},
                              {"pairs", c.icp.pairs},
                              {"iterations", c.icp.iterations},
                              {"converged", c.icp.converged},
                              {"rotation_change_degrees", c.rotation_change_degrees},
                              {"translation_change_mm", c.translation_change_mm},
                              {"source_points", c.source_points},
                              {"reference_points", c.reference_points}};
      if (c.searched) entry["search_yaw_degrees"] = c.search_yaw_degrees;
      report["cameras"].push_back(entry);
      std::printf("camera %d (%s start): rms %.2f mm, inliers %.1f %%, %d iterations%s, moved %.2f deg / %.1f mm from the start\n",
                  static_cast<int>(i) + 2, start.c_str(), c.icp.rms_mm, 100 * c.icp.inlier_fraction, c.icp.iterations,
                  c.icp.converged ? "" : " (not converged)", c.rotation_change_degrees, c.translation_change_mm);
    }
    handpose::WriteCameraRigFile(out, rig);
    if (!report_path.empty()) handpose::WriteFileAtomically(report_path, report.dump(2) + "\n");
    std::printf("wrote %s (%.1f s)\n", out.c_str(), seconds);
  });
}
