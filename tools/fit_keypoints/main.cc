// fit-keypoints: inverse kinematics straight from given keypoints, to check the IK on real data.
//   fit-keypoints --labels FILE [--camera nyu|FILE] [--model FILE] --out poses.jsonl [--report out.json]
//                 [--dof 23|42] [--targets 3d|2d] [--frames N] [--palm-depth-from LABELS]
//                 [--method swarm|lm|swarm+lm|both] [--independent] [--filter] [--seed S]
// FILE is a 14-joint uvd label text file or a joint_data.mat (--view picks its camera; confidence 1),
// or the paper's test_predictions.mat (u, v and confidence of the 14 evaluation joints, no depth: 2D
// targets). --palm-depth-from gives the palm targets the depth of another file's palm joints (the
// labels), the only 3D cue of a 2D run.
#include <chrono>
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
#include "handpose/core/nyu_joints.h"
#include "handpose/core/nyu_mat_files.h"
#include "handpose/core/progress.h"
#include "handpose/eval/load_joint_file.h"
#include "handpose/ik/make_pose_record.h"
#include "handpose/ik/solve_ik_sequence.h"

namespace {

// 14 x (u, v, d or confidence) frames of a label text file, a joint_data.mat (camera `view`) or
// test_predictions.mat (whose third column is the confidence: is_predictions).
handpose::JointFrames ReadKeypointFile(const std::string& path, int view, bool& is_predictions) {
  const handpose::JointFile file = handpose::LoadJointFile(path, view);
  is_predictions = !file.has_depth;
  if (file.has_depth) return file.uvd;
  handpose::JointFrames frames;
  for (const handpose::JointFrame& all : handpose::ReadNyuPredictions(path).uvconf) {
    if (all.rows() != handpose::kNyuJointCount) throw handpose::Error(path + ": expected 36 joints a frame");
    handpose::JointFrame selected(handpose::kNyuEvaluationJointCount, 3);
    for (int i = 0; i < handpose::kNyuEvaluationJointCount; ++i) {
      selected.row(i) = all.row(handpose::NyuEvaluationJointIndices()[static_cast<std::size_t>(i)]);
    }
    frames.push_back(selected);
  }
  return frames;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Inverse kinematics from given keypoints (labels or UV predictions); writes poses.jsonl.",
               "fit-keypoints"};
  std::string labels_path, camera_name = "nyu", model_path, out_path, report_path, palm_depth_path;
  std::string targets_kind = "3d", method = "swarm+lm";
  int dof = 23, frame_count = 0, threads = 0, view = 1;
  bool independent = false, filter = false;
  handpose::IkSequenceOptions options;
  app.add_option("--labels", labels_path, "14-joint uvd label text file, joint_data.mat or test_predictions.mat")
      ->required()->check(CLI::ExistingFile);
  app.add_option("--view", view, "Camera of a joint_data.mat (1-based)")
      ->check(handpose::Count(1, handpose::kMaxCamera))
      ->capture_default_str();
  app.add_option("--camera", camera_name, "Camera preset (nyu, sr305) or camera file")->capture_default_str();
  app.add_option("--model", model_path, "Hand model (default: the embedded default hand)")->check(CLI::ExistingFile);
  app.add_option("--out", out_path, "Poses, one JSON object a line (docs/formats.md)")->required();
  app.add_option("--report", report_path, "Write a JSON summary (residuals, timings)");
  app.add_option("--dof", dof, "Degrees of freedom searched: 23 (the paper's reduction) or 42")
      ->check(CLI::IsMember({23, 42}))->capture_default_str();
  app.add_option("--targets", targets_kind, "3d: (u, v, d) targets from label depth; 2d: (u, v) only")
      ->check(CLI::IsMember({"3d", "2d"}))->capture_default_str();
  app.add_option("--frames", frame_count, "Solve only the first N frames (0 = all)")
      ->check(handpose::Count(0, handpose::kMaxFrames))
      ->capture_default_str();
  app.add_option("--palm-depth-from", palm_depth_path,
                 "Labels (text or joint_data.mat) whose palm depths make the palm targets 3D")->check(CLI::ExistingFile);
  app.add_option("--method", method, "swarm, lm, swarm+lm (LM polishes the swarm's best) or both (keep the lower)")
      ->check(CLI::IsMember({"swarm", "lm", "swarm+lm", "both"}))->capture_default_str();
  app.add_flag("--independent", independent, "Solve every frame from a rigid alignment, not from the previous pose");
  app.add_flag("--filter", filter, "Smooth the coefficients with a constant-velocity Kalman filter");
  app.add_option("--generations", options.solver.generations, "PrPSO generations")
      ->check(handpose::Count(1, handpose::kMaxSteps))
      ->capture_default_str();
  app.add_option("--swarm-size", options.solver.swarm_size, "PrPSO particles")
      ->check(handpose::Count(2, handpose::kMaxSteps))
      ->capture_default_str();
  app.add_option("--lm-iterations", options.solver.lm.max_iterations, "Levenberg-Marquardt iteration budget")
      ->check(handpose::Count(1, handpose::kMaxSteps))
      ->capture_default_str();
  std::string lm_backend = "ceres";
  app.add_option("--lm-backend", lm_backend, "Levenberg-Marquardt: ceres or dense (a small LM without Ceres' set-up)")
      ->check(CLI::IsMember({"ceres", "dense"}))->capture_default_str();
  app.add_option("--scale-frames", options.scale_frames, "Frames the per-user scale is estimated on")
      ->check(handpose::Count(1, handpose::kMaxFrames))
      ->capture_default_str();
  app.add_flag("--per-person,!--one-person", options.per_person_scale,
               "A scale for each person, found where the hand's size changes (the default), or one for all")
      ->capture_default_str();
  app.add_option("--min-person-frames", options.people.min_person_frames,
                 "Frames each person holds at least, for a change of person to be found")
      ->check(handpose::Count(1, handpose::kMaxFrames))
      ->capture_default_str();
  app.add_option("--min-scale-change", options.people.min_scale_change,
                 "Share by which two people's hand scales differ at least, for a change to be found")
      ->check(handpose::FiniteRange(0, 1, handpose::RangeEnd::kOpen, handpose::RangeEnd::kClosed))
      ->capture_default_str();
  app.add_option("--seed", options.solver.seed, "Seed of the swarm")
      ->check(handpose::Seed())
      ->capture_default_str();
  app.add_option("--threads", threads, "Threads scoring the swarm (0 = all cores)")
      ->check(handpose::Count(0, handpose::kMaxThreads))
      ->capture_default_str();

  return handpose::RunTool(app, argc, argv, [&] {
    handpose::CheckOutputs({{"--out", out_path}, {"--report", report_path}},
                           {{"--labels", labels_path}, {"--camera", camera_name}, {"--model", model_path},
                            {"--palm-depth-from", palm_depth_path}});
    const handpose::Camera camera = handpose::LoadCamera(camera_name);
    const handpose::HandModel model =
        handpose::LoadHandModel(model_path.empty() ? handpose::DefaultHandModelPath() : std::filesystem::path(model_path));
    bool is_predictions = false;
    handpose::JointFrames keypoints = ReadKeypointFile(labels_path, view, is_predictions);
    if (frame_count > 0 && frame_count < static_cast<int>(keypoints.size())) {
      keypoints.resize(static_cast<std::size_t>(frame_count));
    }
    handpose::JointFrames palm;
    if (!palm_depth_path.empty()) {
      const handpose::JointFile palm_file = handpose::LoadJointFile(palm_depth_path, view);
      if (!palm_file.has_depth) throw handpose::Error(palm_depth_path + ": has no depth (u, v only)");
      palm = palm_file.uvd;
      if (palm.size() < keypoints.size()) {
        throw handpose::Error(palm_depth_path + ": holds " + std::to_string(palm.size()) + " frames, " +
                              std::to_string(keypoints.size()) + " needed");
      }
    }
    const auto targets_begin = std::chrono::steady_clock::now();
    const std::vector<int> indices = handpose::NyuEvaluationKeypoints(model);
    const std::vector<std::string> names = handpose::NyuEvaluationJointNames();
    std::vector<std::vector<handpose::IkTarget>> frames(keypoints.size());
    for (std::size_t f = 0; f < keypoints.size(); ++f) {
      for (int i = 0; i < handpose::kNyuEvaluationJointCount; ++i) {
        handpose::IkTarget target;
        target.keypoint = indices[static_cast<std::size_t>(i)];
        target.uvd = keypoints[f].row(i).transpose();
        target.confidence = is_predictions ? std::max(0.0, keypoints[f](i, 2)) : 1.0;
        target.has_depth = !is_predictions && targets_kind == "3d" && target.uvd.z() > 0;
        if (!palm.empty() && names[static_cast<std::size_t>(i)].rfind("PALM", 0) == 0 && palm[f](i, 2) > 0) {
          target.uvd.z() = palm[f](i, 2);
          target.has_depth = true;
        }
        if (!target.has_depth) target.uvd.z() = 0;
        frames[f].push_back(target);
      }
    }
    const double targets_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - targets_begin).count() /
        static_cast<double>(std::max<std::size_t>(1, frames.size()));

    options.solver.reduced = dof == 23;
    options.solver.lm.backend = lm_backend == "dense" ? handpose::IkLevenbergMarquardtBackend::kDense
                                                      : handpose::IkLevenbergMarquardtBackend::kCeres;
    options.solver.method = handpose::ParseIkMethod(method);
    options.solver.parallel.num_threads = threads;
    options.temporal_start = !independent;
    options.filter = filter;
    const handpose::IkObjective objective(model, camera.intrinsics, options.solver.objective);
    handpose::ProgressPrinter progress("ik", std::cerr, handpose::StandardErrorIsTerminal());
    const auto begin = std::chrono::steady_clock::now();
    const handpose::IkSequenceResult result = handpose::SolveIkSequence(objective, frames, options, progress.Callback());
    const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    progress.Finish();

    std::vector<handpose::PoseRecord> records;
    double sum_mm = 0, sum_px = 0, sum_objective = 0, sum_swarm_ms = 0, sum_lm_ms = 0;
    int count_mm = 0, kept_lm = 0;
    for (std::size_t f = 0; f < result.frames.size(); ++f) {
      const handpose::IkResult& frame = result.frames[f];
      handpose::PoseRecord record = handpose::MakePoseRecord(objective, static_cast<int>(f + 1), frame, frames[f]);
      record.timings_ms.insert(record.timings_ms.begin(), {"targets", targets_ms});
      record.timings_ms.emplace_back("total", targets_ms + frame.swarm_ms + frame.lm_ms);
      if (std::isfinite(record.residual_mm)) {
        sum_mm += record.residual_mm;
        ++count_mm;
      }
      sum_px += record.residual_px;
      sum_objective += record.objective;
      sum_swarm_ms += frame.swarm_ms;
      sum_lm_ms += frame.lm_ms;
      kept_lm += frame.kept_lm ? 1 : 0;
      records.push_back(std::move(record));
    }
    handpose::WritePoseRecords(out_path, records);
    const double n = static_cast<double>(records.size());
    std::printf("frames %zu, dof %d, method %s, scale %.4f, mean residual %.3f mm (3D targets), %.3f px, "
                "objective %.3f, %.3f ms a frame (swarm %.3f, lm %.3f)\n",
                records.size(), dof, method.c_str(), result.scale, count_mm ? sum_mm / count_mm : 0.0, sum_px / n,
                sum_objective / n, 1000 * total_s / n, sum_swarm_ms / n, sum_lm_ms / n);
    nlohmann::json people = nlohmann::json::array();
    for (std::size_t p = 0; p < result.people.size(); ++p) {
      const int last = p + 1 < result.people.size() ? result.people[p + 1].first_frame : static_cast<int>(records.size());
      people.push_back({{"first_frame", result.people[p].first_frame + 1}, {"last_frame", last},
                        {"scale", result.people[p].scale}});
      if (result.people.size() > 1) {
        std::printf("person %zu: frames %d-%d, scale %.4f\n", p + 1, result.people[p].first_frame + 1, last,
                    result.people[p].scale);
      }
    }
    if (!report_path.empty()) {
      const nlohmann::json report = {
          {"frames", records.size()}, {"dof", dof}, {"method", method}, {"targets", targets_kind},
          {"temporal_start", !independent}, {"filter", filter}, {"scale", result.scale}, {"people", people},
          {"mean_residual_mm", count_mm ? nlohmann::json(sum_mm / count_mm) : nlohmann::json(nullptr)},
          {"mean_residual_px", sum_px / n}, {"mean_objective", sum_objective / n},
          {"ms_per_frame", 1000 * total_s / n}, {"swarm_ms", sum_swarm_ms / n}, {"lm_ms", sum_lm_ms / n},
          {"share_kept_lm", kept_lm / n}, {"generations", options.solver.generations},
          {"swarm_size", options.solver.swarm_size}, {"seed", options.solver.seed}};
      handpose::WriteFileAtomically(report_path, report.dump(2) + "\n");
    }
  });
}
