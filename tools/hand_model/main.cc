// hand-model: inspect, pose and fit the hand model.
//   hand-model info --model FILE [--report out.json]
//   hand-model overlap --coeffs FILE [--scale S] [--report out.json]
//   hand-model pose --model FILE --coeffs FILE [--line N] [--scale S] --out mesh.ply [--keypoints out.json]
//   hand-model decimate --model FILE --triangles N --out model.hand [--report out.json]
//   hand-model shape --model FILE --shape shape.json --out model.hand
//   hand-model fit-keypoints --model FILE --labels LABELS [--camera nyu|FILE] [--dof 42|23]
//                            [--frames N] [--coeffs out.txt] [--report out.json]
#include <algorithm>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "common/option_checks.h"
#include "common/output_checks.h"
#include "common/run_tool.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/joints_text.h"
#include "handpose/model/decimate_skinned_mesh.h"
#include "handpose/model/fit_keypoint_sequence.h"
#include "handpose/model/hand_model_file.h"
#include "handpose/model/influence_limit_error.h"
#include "handpose/model/hand_model.h"
#include "handpose/model/hand_shape.h"
#include "handpose/model/hand_shape_file.h"
#include "handpose/model/nyu_keypoint_targets.h"
#include "handpose/model/pose_file.h"
#include "handpose/model/write_ply.h"

namespace {

nlohmann::json ModelInfo(const handpose::HandModel& model) {
  const handpose::SkinnedMesh& mesh = model.mesh();
  const handpose::InfluenceLimitError limit = handpose::MeasureInfluenceLimitError(model, 4);
  nlohmann::json joints = nlohmann::json::array();
  for (const handpose::Joint& joint : mesh.skeleton.joints()) joints.push_back(joint.name);
  nlohmann::json keypoints = nlohmann::json::array();
  for (const handpose::Keypoint& keypoint : model.keypoints()) keypoints.push_back(keypoint.name);
  return {{"vertices", model.source().source_vertex_count},
          {"mesh_vertices", mesh.vertex_count()},
          {"faces", mesh.source_face_count},
          {"triangles", mesh.triangle_count()},
          {"detached_triangles", model.source().detached_triangles},
          {"joints", joints},
          {"keypoints", keypoints},
          {"max_influences", mesh.MaxInfluences()},
          {"limit_4_influences", {{"vertices_changed", limit.vertices_changed},
                                  {"max_error_mm", limit.max_error_mm},
                                  {"mean_error_mm", limit.mean_error_mm}}},
          {"millimetres_per_unit", model.source().millimetres_per_unit}};
}

nlohmann::json KeypointsJson(const handpose::HandModel& model, const std::vector<Eigen::Vector3d>& positions) {
  nlohmann::json json = nlohmann::json::object();
  for (std::size_t k = 0; k < positions.size(); ++k) {
    json[model.keypoints()[k].name] = {positions[k].x(), positions[k].y(), positions[k].z()};
  }
  return json;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Inspects, poses and fits the hand model.", "hand-model"};
  app.require_subcommand(1);
  std::string model_path, report_path, coeffs_path, out_path, keypoints_path, labels_path, camera_name = "nyu";
  int line = 1, dof = 42, frame_count = 0;
  double scale = 1.0;

  CLI::App* info = app.add_subcommand("info", "Counts of the model: vertices, faces, joints, keypoints, influences");
  info->add_option("--model", model_path, "Hand model: .hand, COLLADA .dae or glTF .glb (default: the embedded default hand)")
      ->check(CLI::ExistingFile);
  info->add_option("--report", report_path, "Write the counts as JSON to this file");

  CLI::App* pose = app.add_subcommand("pose", "Poses the mesh with coefficients; writes a PLY and the keypoints");
  pose->add_option("--model", model_path, "Hand model (default: the embedded default hand)")->check(CLI::ExistingFile);
  pose->add_option("--coeffs", coeffs_path, "Coefficient file (42 numbers a line)")->required()->check(CLI::ExistingFile);
  pose->add_option("--line", line, "Which pose of the file (1-based)")
      ->check(handpose::Count(1, handpose::kMaxFrames))
      ->capture_default_str();
  pose->add_option("--scale", scale, "Per-user scale")
      ->check(handpose::FiniteRange(0, 10, handpose::RangeEnd::kOpen, handpose::RangeEnd::kClosed))
      ->capture_default_str();
  pose->add_option("--out", out_path, "Posed mesh, PLY")->required();
  pose->add_option("--keypoints", keypoints_path, "Posed keypoints (camera frame, mm), JSON");

  CLI::App* overlap = app.add_subcommand(
      "overlap", "Sphere overlap P(C) (mm) of every pose of a coefficient file, and the worst pair of spheres");
  overlap->add_option("--model", model_path, "Hand model (default: the embedded default hand)")->check(CLI::ExistingFile);
  overlap->add_option("--coeffs", coeffs_path, "Coefficient file (42 numbers a line)")->required()->check(CLI::ExistingFile);
  overlap->add_option("--scale", scale, "Per-user scale")
      ->check(handpose::FiniteRange(0, 10, handpose::RangeEnd::kOpen, handpose::RangeEnd::kClosed))
      ->capture_default_str();
  overlap->add_option("--report", report_path, "Write the overlap of every pose as JSON");

  int target_triangles = 3381;
  CLI::App* decimate = app.add_subcommand("decimate", "Simplifies the mesh (quadric decimation), keeping skin weights");
  decimate->add_option("--model", model_path, "Hand model (default: the embedded default hand)")->check(CLI::ExistingFile);
  decimate->add_option("--triangles", target_triangles, "Triangles of the result")
      ->check(handpose::Count(4, 10000000))
      ->capture_default_str();
  decimate->add_option("--out", out_path, "Decimated model, handpose .hand file")->required();
  decimate->add_option("--report", report_path, "Write counts and the geometric error as JSON");

  std::string shape_path;
  CLI::App* shape = app.add_subcommand(
      "shape", "Makes a user's model: the base model with a hand shape file's finger lengths and thickness (its "
               "scale is the trackers' and fitters' own: they estimate it, or take --scale)");
  shape->add_option("--model", model_path, "Base hand model (default: the embedded default hand)")->check(CLI::ExistingFile);
  shape->add_option("--shape", shape_path, "Hand shape file (fit-dataset's fit/shape_<frame>.json, docs/formats.md)")
      ->required()
      ->check(CLI::ExistingFile);
  shape->add_option("--out", out_path, "The user's model, handpose .hand file")->required();

  CLI::App* fit = app.add_subcommand("fit-keypoints", "Fits coefficients and a per-user scale to 14-joint labels");
  fit->add_option("--model", model_path, "Hand model (default: the embedded default hand)")->check(CLI::ExistingFile);
  fit->add_option("--labels", labels_path, "14-joint uvd labels (text format)")->required()->check(CLI::ExistingFile);
  fit->add_option("--camera", camera_name, "Camera preset or file for uvd -> xyz")->capture_default_str();
  fit->add_option("--dof", dof, "Degrees of freedom: 42 (all coefficients) or 23 (the IK reduction)")
      ->check(CLI::IsMember({42, 23}))->capture_default_str();
  fit->add_option("--frames", frame_count, "Fit only the first N frames (0 = all)")
      ->check(handpose::Count(0, handpose::kMaxFrames))
      ->capture_default_str();
  fit->add_option("--coeffs", coeffs_path, "Write the fitted coefficients (one line a frame)");
  fit->add_option("--report", report_path, "Write residuals as JSON");

  return handpose::RunTool(app, argc, argv, [&] {
    if (*info) handpose::CheckOutputs({{"--report", report_path}}, {{"--model", model_path}});
    if (*pose) {
      handpose::CheckOutputs({{"--out", out_path}, {"--keypoints", keypoints_path}},
                             {{"--model", model_path}, {"--coeffs", coeffs_path}});
    }
    if (*overlap) handpose::CheckOutputs({{"--report", report_path}}, {{"--model", model_path}, {"--coeffs", coeffs_path}});
    if (*decimate) handpose::CheckOutputs({{"--out", out_path}, {"--report", report_path}}, {{"--model", model_path}});
    if (*shape) handpose::CheckOutputs({{"--out", out_path}}, {{"--model", model_path}, {"--shape", shape_path}});
    if (*fit) {
      handpose::CheckOutputs({{"--coeffs", coeffs_path}, {"--report", report_path}},
                             {{"--model", model_path}, {"--labels", labels_path}, {"--camera", camera_name}});
    }
    const handpose::HandModel model =
        handpose::LoadHandModel(model_path.empty() ? handpose::DefaultHandModelPath() : std::filesystem::path(model_path));
    if (*info) {
      const nlohmann::json json = ModelInfo(model);
      std::cout << json.dump(2) << std::endl;
      if (!report_path.empty()) handpose::WriteFileAtomically(report_path, json.dump(2) + "\n");
    } else if (*pose) {
      const std::vector<handpose::PoseCoefficients> poses = handpose::ReadPoseFile(coeffs_path);
      if (line < 1 || line > static_cast<int>(poses.size())) {
        throw handpose::Error(coeffs_path + ": has " + std::to_string(poses.size()) + " poses, --line " +
                              std::to_string(line) + " asked for");
      }
      const handpose::PoseCoefficients& coefficients = poses[static_cast<std::size_t>(line - 1)];
      Eigen::Matrix3Xf positions;
      model.PoseMesh(coefficients, scale, positions);
      handpose::WritePly(out_path, positions, handpose::Triangles(model.mesh()));
      if (!keypoints_path.empty()) {
        handpose::WriteFileAtomically(keypoints_path,
                                      KeypointsJson(model, model.KeypointPositions(coefficients, scale)).dump(2) + "\n");
      }
    } else if (*overlap) {
      const std::vector<handpose::PoseCoefficients> poses = handpose::ReadPoseFile(coeffs_path);
      nlohmann::json per_pose = nlohmann::json::array();
      double sum = 0, worst = 0;
      for (std::size_t p = 0; p < poses.size(); ++p) {
        const handpose::SphereOverlap pose_overlap =
            handpose::MeasureSphereOverlap(model.keypoints(), model.KeypointPositions(poses[p], scale), scale);
        const std::string pair = pose_overlap.total_mm > 0 ? model.keypoints()[pose_overlap.worst_first].name + "/" +
                                                                 model.keypoints()[pose_overlap.worst_second].name
                                                           : "-";
        std::printf("%zu %.3f %s %.3f\n", p + 1, pose_overlap.total_mm, pair.c_str(), pose_overlap.worst_mm);
        per_pose.push_back({{"pose", p + 1}, {"overlap_mm", pose_overlap.total_mm}, {"worst_pair", pair},
                            {"worst_overlap_mm", pose_overlap.worst_mm}});
        sum += pose_overlap.total_mm;
        worst = std::max(worst, pose_overlap.total_mm);
      }
      const double mean = poses.empty() ? 0.0 : sum / static_cast<double>(poses.size());
      std::printf("poses %zu, mean overlap %.3f mm, largest %.3f mm\n", poses.size(), mean, worst);
      if (!report_path.empty()) {
        const nlohmann::json json = {{"poses", poses.size()}, {"mean_overlap_mm", mean}, {"max_overlap_mm", worst},
                                     {"per_pose", per_pose}};
        handpose::WriteFileAtomically(report_path, json.dump(2) + "\n");
      }
    } else if (*decimate) {
      handpose::DecimationOptions options;
      options.target_triangles = target_triangles;
      handpose::DecimationReport report;
      const handpose::SkinnedMesh decimated = handpose::DecimateSkinnedMesh(model.mesh(), options, &report);
      handpose::HandModelSource source = model.source();
      source.source_vertex_count = decimated.vertex_count();
      handpose::WriteHandModelFile(out_path, handpose::HandModel(decimated, model.keypoints(), source));
      const nlohmann::json json = {{"triangles_before", report.triangles_before}, {"triangles_after", report.triangles_after},
                                   {"vertices_before", report.vertices_before},   {"vertices_after", report.vertices_after},
                                   {"max_error_mm", report.max_error_mm},         {"mean_error_mm", report.mean_error_mm}};
      std::cout << json.dump(2) << std::endl;
      if (!report_path.empty()) handpose::WriteFileAtomically(report_path, json.dump(2) + "\n");
    } else if (*shape) {
      const handpose::HandShape hand_shape = handpose::ReadHandShapeFile(shape_path);
      handpose::WriteHandModelFile(out_path, handpose::ApplyHandShape(model, hand_shape));
      std::printf("%s: finger lengths and thickness of %s applied (its scale %.4f is left to the tools' --scale)\n",
                  out_path.c_str(), shape_path.c_str(), hand_shape.scale);
    } else {
      const handpose::Camera camera = handpose::LoadCamera(camera_name);
      handpose::JointFrames labels = handpose::ReadJointsText(labels_path);
      if (frame_count > 0 && frame_count < static_cast<int>(labels.size())) labels.resize(static_cast<std::size_t>(frame_count));
      std::vector<std::vector<handpose::KeypointTarget>> targets;
      for (std::size_t f = 0; f < labels.size(); ++f) {
        try {
          targets.push_back(handpose::NyuEvaluationTargets(model, labels[f], camera.intrinsics));
        } catch (const handpose::Error& e) {
          throw handpose::Error(labels_path + ": frame " + std::to_string(f + 1) + ": " + e.what());
        }
      }
      handpose::KeypointSequenceFitOptions options;
      options.frame.reduced = dof == 23;
      handpose::ProgressPrinter progress("fitting", std::cerr, handpose::StandardErrorIsTerminal());
      const handpose::KeypointSequenceFit result =
          handpose::FitKeypointSequence(model, targets, options, progress.Callback());
      progress.Finish();
      std::printf("frames %zu, dof %d, scale %.4f, mean keypoint residual %.3f mm (worst frame %.3f mm)\n",
                  result.frames.size(), dof, result.scale, result.mean_error_mm, result.max_frame_error_mm);
      if (!coeffs_path.empty()) {
        std::vector<handpose::PoseCoefficients> poses;
        for (const handpose::KeypointFit& frame : result.frames) poses.push_back(frame.coefficients);
        handpose::WritePoseFile(coeffs_path, poses);
      }
      if (!report_path.empty()) {
        nlohmann::json per_frame = nlohmann::json::array();
        for (const handpose::KeypointFit& frame : result.frames) per_frame.push_back(frame.mean_error_mm);
        const nlohmann::json json = {{"frames", result.frames.size()},   {"dof", dof},
                                     {"scale", result.scale},           {"mean_error_mm", result.mean_error_mm},
                                     {"max_frame_error_mm", result.max_frame_error_mm}, {"per_frame_mm", per_frame}};
        handpose::WriteFileAtomically(report_path, json.dump(2) + "\n");
      }
    }
  });
}
