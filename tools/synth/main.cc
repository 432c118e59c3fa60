// synth: synthetic depth datasets with full ground truth (depth, hand masks, keypoints, coefficients)
// in handpose's NYU-compatible layout.
//   synth --out DIR --frames N [--cameras 1|2|3] [--camera nyu|sr305|FILE] [--seed S] [--model FILE] [--sequence] [--report out.json]
#include <algorithm>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "common/option_checks.h"
#include "common/output_checks.h"
#include "common/run_tool.h"
#include "common/shard_flags.h"
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "handpose/core/camera_presets.h"
#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/file_io.h"
#include "handpose/core/nyu_mat_files.h"
#include "handpose/core/png_io.h"
#include "handpose/core/draw_depth_preview.h"
#include "handpose/core/error.h"
#include "handpose/ik/pose_record.h"
#include "handpose/model/hand_model.h"
#include "handpose/model/hand_side.h"
#include "handpose/model/libhand_pose.h"
#include "handpose/model/pose_file.h"
#include "handpose/synth/synthesize_dataset.h"

int main(int argc, char** argv) {
  CLI::App app{"Renders a synthetic depth dataset with ground truth (NYU-compatible layout).", "synth"};
  handpose::SynthOptions options;
  std::string out, model_path, report_path, poses_dir;
  app.add_option("--out", out, "Output dataset folder")->required();
  app.add_option("--frames", options.frames, "Frames to render")
      ->check(handpose::Count(1, handpose::kMaxFrames))
      ->capture_default_str();
  app.add_option("--cameras", options.cameras, "Cameras (1-3, 45 degrees apart)")
      ->check(handpose::Count(1, 3))
      ->capture_default_str();
  app.add_option("--seed", options.seed, "Seed of every random step (same seed, same files)")
      ->check(handpose::Seed())
      ->capture_default_str();
  std::string camera_name = "nyu";
  app.add_option("--camera", camera_name,
                 "Camera preset (nyu, sr305) or camera file whose intrinsics render the frames (the depth is "
                 "written in mm whatever its depth unit)")
      ->capture_default_str();
  app.add_option("--model", model_path, "Hand model (default: the embedded default hand; LibHand .dae works)")
      ->check(CLI::ExistingFile);
  app.add_option("--named-poses", poses_dir, "Folder of LibHand pose files (*.yml) to pass through");
  std::string examples_path;
  app.add_option("--example-poses", examples_path,
                 "Draw every pose around one of these whole poses: a coefficient file or a poses.jsonl "
                 "(fit-keypoints, track), e.g. fitted to labelled captures")
      ->check(CLI::ExistingFile);
  app.add_option("--example-position-spread-mm", options.poses.example_position_spread_mm,
                 "With --example-poses: normal spread of the position on each axis (mm)")
      ->check(handpose::FiniteNonNegative())
      ->capture_default_str();
  app.add_option("--example-rotation-spread", options.poses.example_rotation_spread,
                 "With --example-poses: normal spread of the orientation (rad, about a random axis)")
      ->check(handpose::FiniteNonNegative())
      ->capture_default_str();
  app.add_option("--example-angle-spread", options.poses.example_angle_spread,
                 "With --example-poses: normal spread of each joint angle (fraction of its range)")
      ->check(handpose::FiniteNonNegative())
      ->capture_default_str();
  app.add_option("--example-orientation-mix", options.poses.example_orientation_mix_probability,
                 "With --example-poses: probability that a pose takes another example's orientation")
      ->check(handpose::FiniteRange(0, 1))->capture_default_str();
  app.add_option("--example-random-orientation", options.poses.example_random_orientation_probability,
                 "With --example-poses: probability that a pose takes a random orientation (up to --max-rotation) "
                 "instead of its example's")
      ->check(handpose::FiniteRange(0, 1))->capture_default_str();
  app.add_option("--example-digit-mix", options.poses.example_digit_mix_probability,
                 "With --example-poses: probability, for each digit, that it takes another example's angles")
      ->check(handpose::FiniteRange(0, 1))->capture_default_str();
  app.add_option("--max-rotation", options.poses.max_rotation,
                 "Largest rotation of a random orientation away from the palm facing the camera (rad; pi: "
                 "every orientation, the back of the hand too)")
      ->check(handpose::FiniteRange(0, 3.14159))->capture_default_str();
  app.add_option("--max-sphere-overlap", options.poses.max_sphere_overlap_mm,
                 "Joint angles whose keypoint spheres overlap more than this (mm) are drawn again, fingers "
                 "passing through each other (negative: not checked)")
      ->check(handpose::Finite())
      ->capture_default_str();
  app.add_option("--users", options.users, "Users (hand and arm shapes), each a contiguous block of frames")
      ->check(handpose::Count(1, 10000))->capture_default_str();
  std::string side = "right";
  app.add_option("--side", side,
                 "The hand shown: right, or left (the model's mirror image, every pose mirrored: NYU's poses "
                 "become a left hand's)")
      ->check(CLI::IsMember({"right", "left"}))
      ->capture_default_str();
  app.add_option("--hands", options.hands,
                 "Hands shown: 1, or 2 (a second hand of the other side, the next user's, apart from the first; "
                 "its truth in joint_data_hand2.mat and coefficients_hand2.txt)")
      ->check(CLI::IsMember({1, 2}))
      ->capture_default_str();
  app.add_option("--min-hand-gap-mm", options.min_hand_gap_mm,
                 "--hands 2: the two hands' roots lie on either side of the camera's axis, at least this far apart "
                 "in x (mm)")
      ->check(handpose::FiniteRange(0, 1000))
      ->capture_default_str();
  app.add_option("--second-hand-away", options.second_hand_away_share,
                 "--hands 2: the share of each user's frames over which the second hand leaves the view and comes "
                 "back")
      ->check(handpose::FiniteRange(0, 1, handpose::RangeEnd::kClosed, handpose::RangeEnd::kOpen))
      ->capture_default_str();
  app.add_option("--shown-hand", options.shown_hand,
                 "--hands 2: draw only this hand (1 or 2; 0: both), the other's truth still written: the same "
                 "motion as a one-hand set")
      ->check(CLI::IsMember({0, 1, 2}))
      ->capture_default_str();
  app.add_option("--wrist-margin-mm", options.wrist_margin_mm,
                 "Hand masks end this far past the wrist crease, towards the elbow (mm)")
      ->check(handpose::FiniteRange(0, 100))
      ->capture_default_str();
  app.add_option("--min-thickness-mm", options.user_shape.min_thickness_offset_mm,
                 "Users' hand thickness offset, least (mm along the surface normals; 0 = the model's own)")
      ->check(handpose::FiniteRange(-10, 10, handpose::RangeEnd::kOpen, handpose::RangeEnd::kOpen))
      ->capture_default_str();
  app.add_option("--max-thickness-mm", options.user_shape.max_thickness_offset_mm,
                 "Users' hand thickness offset, most (drawn uniformly per user between the two)")
      ->check(handpose::FiniteRange(-10, 10, handpose::RangeEnd::kOpen, handpose::RangeEnd::kOpen))
      ->capture_default_str();
  bool camera_1_view_only = false;
  app.add_flag("--hand-in-camera-1-view-only", camera_1_view_only,
               "With 2-3 cameras, place the hand in camera 1's view only (default: where every camera sees it)");
  app.add_flag("--sequence", options.sequence, "Smooth motion (for fitting) instead of independent poses (for training)");
  app.add_flag("--zero-background", options.sensor.zero_background, "Zero every non-hand pixel");
  app.add_flag("--color", options.color, "Also write rgb_<k>_<f>.png with the hand painted red (for label-hands)");
  app.add_option("--report", report_path, "Write a JSON summary (by a run that covers every frame: not a shard's)");
  std::string preview_path;
  app.add_option("--preview", preview_path,
                 "Also write a PNG of frame 1 (every camera side by side) with its keypoints (not by a shard)");
  const handpose::ShardOptions shard_options(app, "Render part k of N of the frames (a contiguous block), as k/N; no summary files",
                                             "Render nothing: check that the frames of all N shards are there and whole, "
                                             "then write the summary files (same flags otherwise)");
  return handpose::RunTool(app, argc, argv, [&] {
    options.side = handpose::ParseHandSide(side, "--side");
    const std::vector<handpose::FlagPath> inputs = {{"--camera", camera_name}, {"--model", model_path},
                                                    {"--named-poses", poses_dir}, {"--example-poses", examples_path}};
    handpose::CheckOutputsAreNotInputs({{"--out", out}}, inputs);
    handpose::CheckOutputs({{"--report", report_path}, {"--preview", preview_path}}, inputs);
    handpose::CheckOutputFolders({{"--out", out}});
    handpose::RemoveDeadWritersTemporariesBeside({{"--report", report_path}, {"--preview", preview_path}});
    options.out = out;
    const handpose::ShardFlags shard = shard_options.Parse();
    options.shard = shard.shard;
    options.shards = shard.shards;
    options.merge_shards = shard.merge;
    options.camera = handpose::LoadCamera(camera_name).intrinsics;
    options.camera.depth_unit_mm = 1;
    options.hand_in_every_view = !camera_1_view_only;
    if (!poses_dir.empty()) {
      for (const auto& entry : std::filesystem::directory_iterator(poses_dir)) {
        if (entry.path().extension() != ".yml") continue;
        options.poses.named_poses.push_back(
            handpose::LibHandPoseToCoefficients(handpose::ReadLibHandPose(entry.path()), handpose::PoseCoefficients::Zero())
                .coefficients);
      }
      std::sort(options.poses.named_poses.begin(), options.poses.named_poses.end(),
                [](const auto& a, const auto& b) { return std::lexicographical_compare(a.data(), a.data() + a.size(), b.data(), b.data() + b.size()); });
    }
    if (!examples_path.empty()) {
      if (std::filesystem::path(examples_path).extension() == ".jsonl") {
        for (const handpose::PoseRecord& record : handpose::ReadPoseRecords(examples_path)) {
          if (record.has_pose) options.poses.example_poses.push_back(record.coefficients);
        }
      } else {
        options.poses.example_poses = handpose::ReadPoseFile(examples_path);
      }
      if (options.poses.example_poses.empty()) throw handpose::Error(examples_path + ": holds no pose");
    }
    const handpose::HandModel model =
        handpose::LoadHandModel(model_path.empty() ? handpose::DefaultHandModelPath() : std::filesystem::path(model_path));
    handpose::ProgressPrinter progress("synth", std::cerr, handpose::StandardErrorIsTerminal());
    const handpose::SynthReport report = handpose::SynthesizeDataset(model, options, progress.Callback());
    progress.Finish();
    if (!report.complete) {
      const handpose::FrameRange range = handpose::SynthShardFrames(options.frames, options.shard, options.shards);
      std::printf("%s: shard %d/%d, frames %d-%d x %d cameras (%d written), %.0f hand pixels a frame; "
                  "the summary files come with --merge-shards %d\n",
                  out.c_str(), options.shard, options.shards, range.first + 1, range.end, report.cameras, report.frames_written,
                  report.mean_hand_pixels, options.shards);
      return;
    }
    std::printf("%s: %d frames x %d cameras (%d written), %zu user(s), first user's scale %.3f, %.0f hand pixels a frame\n",
                out.c_str(), report.frames, report.cameras, report.frames_written, report.users.size(), report.users[0].scale,
                report.mean_hand_pixels);
    if (!preview_path.empty()) {
      const handpose::NyuJointData joints = handpose::ReadNyuJointData(options.out / handpose::kJointDataFileName);
      std::vector<cv::Mat> views;
      for (int k = 1; k <= options.cameras; ++k) {
        const cv::Mat depth = handpose::ReadDepthPng(options.out / handpose::DatasetFrameFileName(handpose::FrameKind::kDepth, k, 1));
        const auto mask_path = options.out / handpose::DatasetFrameFileName(handpose::FrameKind::kMask, k, 1);
        views.push_back(handpose::DrawDepthPreview(depth, handpose::ReadPng(mask_path),
                                                   joints.joint_uvd[static_cast<std::size_t>(k - 1)][0]));
      }
      cv::Mat picture;
      cv::hconcat(views, picture);
      handpose::WriteColorPng(preview_path, picture);
    }
    if (!report_path.empty()) {
      nlohmann::json users = nlohmann::json::array();
      for (const handpose::SynthUser& user : report.users) users.push_back(handpose::SynthUserToJson(user));
      const nlohmann::json json = {{"frames", report.frames}, {"cameras", report.cameras},
                                   {"frames_written", report.frames_written}, {"users", users},
                                   {"mean_hand_pixels", report.mean_hand_pixels}};
      handpose::WriteFileAtomically(report_path, json.dump(2) + "\n");
    }
  });
}
