#include "handpose/fit/fit_dataset.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/png_io.h"
#include "handpose/core/nyu_joints.h"
#include "handpose/core/nyu_mat_files.h"
#include "handpose/fit/evaluate_fit.h"
#include "handpose/model/hand_shape_file.h"
#include "handpose/model/pose_file.h"
#include "handpose/synth/synthesize_dataset.h"
#include "testing/error_of.h"
#include "testing/libhand_model.h"
#include "testing/small_camera.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

// A tiny synthetic dataset: 4 frames of 2 users (two sequences), 2 cameras at quarter resolution.
std::filesystem::path MakeSequences(const std::filesystem::path& dir) {
  SynthOptions synth;
  synth.out = dir / "data";
  synth.frames = 4;
  synth.users = 2;
  synth.cameras = 2;
  synth.sequence = true;
  synth.seed = 5;
  synth.camera = testing::SmallNyuCamera(4);
  synth.sensor.thin_width_px /= 4;
  synth.poses.min_depth_mm = 350;
  synth.poses.max_depth_mm = 550;
  SynthesizeDataset(testing::DefaultHandModel(), synth);
  return synth.out;
}

FitDatasetOptions QuickOptions(const std::filesystem::path& data, const std::filesystem::path& out) {
  FitDatasetOptions options;
  options.data = data;
  options.out = out;
  options.init = data / "coefficients.txt";  // one pose per frame: each sequence starts from its truth
  options.cameras = {1, 2};
  options.frame.swarm.max_generations = 4;
  options.frame.simplex.max_evaluations = 60;
  options.restart_ratio = 0;
  // These tests measure the fitter against synth's truth, so they hand it the true masks and shapes.
  options.dataset_masks = true;
  options.oracle_shape = true;
  return options;
}

class FitDatasetTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir;
    data_ = new std::filesystem::path(MakeSequences(dir_->path()));
  }
  static void TearDownTestSuite() {
    delete data_;
    delete dir_;
  }
  static testing::TempDir* dir_;
  static std::filesystem::path* data_;
};
testing::TempDir* FitDatasetTest::dir_ = nullptr;
std::filesystem::path* FitDatasetTest::data_ = nullptr;

TEST_F(FitDatasetTest, WritesTheLayoutAndAResumeRefitsOnlyWhatIsMissing) {
  const FitDatasetOptions options = QuickOptions(*data_, *dir_ / "one");
  const FitDatasetReport first = FitDataset(testing::DefaultHandModel(), options);
  EXPECT_EQ(first.frames, 4);
  EXPECT_EQ(first.frames_fitted, 4);
  ASSERT_TRUE(first.complete);
  for (const char* file : {"coefficients.txt", "joint_data.mat", "cameras.json", "fit_report.json", "synthdepth_2_0000004.png"}) {
    EXPECT_TRUE(std::filesystem::exists(options.out / file)) << file;
  }
  const NyuJointData joints = ReadNyuJointData(options.out / "joint_data.mat");
  ASSERT_EQ(joints.joint_xyz.size(), 2u);
  EXPECT_EQ(joints.joint_xyz[1].size(), 4u);
  // Started from the truth, the fit stays close to it.
  EXPECT_LT(EvaluateFit(*data_, options.out).mean_error_mm, 8.0);

  // A run killed during frame 3: its result file is missing (it is written last). The rerun fits
  // frame 3 alone, from frame 2's result, and gets the same numbers.
  const std::vector<PoseCoefficients> poses = ReadPoseFile(options.out / "coefficients.txt");
  std::filesystem::remove(options.out / "fit" / "frame_0000003.json");
  std::filesystem::remove(options.out / "coefficients.txt");
  const FitDatasetReport resumed = FitDataset(testing::DefaultHandModel(), options);
  EXPECT_EQ(resumed.frames_fitted, 1);
  EXPECT_TRUE(resumed.complete);
  EXPECT_EQ(ReadPoseFile(options.out / "coefficients.txt"), poses);
}

TEST_F(FitDatasetTest, TheEvaluationSaysWhichPartOfTheHandIsOff) {
  // The truth against itself with the index finger's keypoints (NYU's F4) moved 6 mm in camera 1.
  const std::filesystem::path moved = *dir_ / "moved_index";
  std::filesystem::create_directories(moved);
  std::filesystem::copy_file(*data_ / "coefficients.txt", moved / "coefficients.txt");
  NyuJointData joints = ReadNyuJointData(*data_ / "joint_data.mat");
  for (JointFrame& frame : joints.joint_xyz[0]) {
    for (int j = 0; j < kNyuJointCount; ++j) {
      if (NyuJointNames()[static_cast<std::size_t>(j)].rfind("F4_", 0) == 0) frame(j, 2) += 6.0;
    }
  }
  WriteNyuJointData(moved / "joint_data.mat", joints);
  const FitEvaluation evaluation = EvaluateFit(*data_, moved);
  ASSERT_EQ(evaluation.part_errors_mm.size(), 6u);
  for (const auto& [part, error] : evaluation.part_errors_mm) EXPECT_NEAR(error, part == "index" ? 6.0 : 0.0, 1e-9) << part;
  EXPECT_NEAR(evaluation.mean_error_mm, 6.0 * 6 / kNyuJointCount, 1e-9);
  EXPECT_NEAR(evaluation.ToJson().at("part_errors_mm").at("index").get<double>(), 6.0, 1e-9);
}

TEST_F(FitDatasetTest, FollowingTheHandResumesAlike) {
  // Frame 4 (the second of user 2's sequence) refitted alone: its start moves by the hand's shift
  // since frame 3, which the resumed run reads again for it.
  FitDatasetOptions options = QuickOptions(*data_, *dir_ / "follow");
  options.follow_hand = true;
  ASSERT_TRUE(FitDataset(testing::DefaultHandModel(), options).complete);
  EXPECT_LT(EvaluateFit(*data_, options.out).mean_error_mm, 8.0);
  const std::vector<PoseCoefficients> poses = ReadPoseFile(options.out / "coefficients.txt");
  std::filesystem::remove(options.out / "fit" / "frame_0000004.json");
  std::filesystem::remove(options.out / "coefficients.txt");
  EXPECT_EQ(FitDataset(testing::DefaultHandModel(), options).frames_fitted, 1);
  EXPECT_EQ(ReadPoseFile(options.out / "coefficients.txt"), poses);
}

TEST_F(FitDatasetTest, ShardsTogetherGiveWhatOneRunGives) {
  const FitDatasetOptions whole = QuickOptions(*data_, *dir_ / "whole");
  FitDataset(testing::DefaultHandModel(), whole);
  FitDatasetOptions shard = QuickOptions(*data_, *dir_ / "sharded");
  shard.shards = 2;
  shard.shard = 2;
  const FitDatasetReport second = FitDataset(testing::DefaultHandModel(), shard);
  EXPECT_EQ(second.frames_fitted, 2);  // the second user's sequence
  EXPECT_FALSE(second.complete);
  // The merge refuses while shard 1's sequence is missing, naming it.
  FitDatasetOptions merge = shard;
  merge.merge_shards = true;
  const std::string refused = testing::ErrorOf([&] { FitDataset(testing::DefaultHandModel(), merge); });
  EXPECT_NE(refused.find("shard 1/2 lacks 2 frames, the first 1"), std::string::npos) << refused;
  shard.shard = 1;
  EXPECT_FALSE(FitDataset(testing::DefaultHandModel(), shard).complete);  // the summary is the merge's
  EXPECT_FALSE(std::filesystem::exists(shard.out / "coefficients.txt"));
  const FitDatasetReport merged = FitDataset(testing::DefaultHandModel(), merge);
  EXPECT_TRUE(merged.complete);
  EXPECT_EQ(merged.frames_fitted, 0);
  for (const char* name : {"coefficients.txt", "joint_data.mat", "cameras.json"}) {
    EXPECT_EQ(ReadFileText(shard.out / name), ReadFileText(whole.out / name)) << name;
  }
}

// The frame's record in a fitted dataset.
nlohmann::json FrameRecord(const std::filesystem::path& out, int frame) {
  std::ifstream in(out / "fit" / ("frame_000000" + std::to_string(frame) + ".json"));
  return nlohmann::json::parse(in);
}

// A copy of the data in which no camera sees the hand in the given frames (their masks emptied, as
// a hand that left the view, or that the forest missed, leaves them).
std::filesystem::path WithoutTheHand(const std::filesystem::path& data, const std::filesystem::path& copy,
                                     const std::vector<int>& frames) {
  std::filesystem::copy(data, copy, std::filesystem::copy_options::recursive);
  for (int f : frames) {
    for (int camera : {1, 2}) {
      const std::filesystem::path mask = copy / DatasetFrameFileName(FrameKind::kMask, camera, f);
      WritePng(mask, cv::Mat::zeros(ReadPng(mask).size(), CV_8UC1));
    }
  }
  return copy;
}

TEST_F(FitDatasetTest, AFrameWithoutTheHandKeepsItsStartAndTheSequenceGoesOnAlikeWhenResumed) {
  // Frame 3 opens the second sequence: it keeps its start pose, and frame 4 is fitted from there.
  const std::filesystem::path data = WithoutTheHand(*data_, *dir_ / "no_hand_3", {3});
  FitDatasetOptions options = QuickOptions(data, *dir_ / "no_hand_3_fit");
  const FitDatasetReport report = FitDataset(testing::DefaultHandModel(), options);
  ASSERT_TRUE(report.complete);
  EXPECT_EQ(report.frames_without_hand, 1);
  const nlohmann::json frame3 = FrameRecord(options.out, 3), frame4 = FrameRecord(options.out, 4);
  EXPECT_FALSE(frame3.at("hand_seen").get<bool>());
  EXPECT_TRUE(frame4.at("hand_seen").get<bool>());
  const std::vector<PoseCoefficients> poses = ReadPoseFile(options.out / "coefficients.txt");
  EXPECT_EQ(poses[2], ReadPoseFile(data / "coefficients.txt")[2]);
  std::ifstream summary(options.out / "fit_report.json");
  EXPECT_FALSE(nlohmann::json::parse(summary).at("per_frame")[2].at("hand_seen").get<bool>());
  // Resumed after the frame without the hand: the same pose for frame 4.
  std::filesystem::remove(options.out / "fit" / "frame_0000004.json");
  EXPECT_EQ(FitDataset(testing::DefaultHandModel(), options).frames_fitted, 1);
  EXPECT_EQ(ReadPoseFile(options.out / "coefficients.txt"), poses);

  // A sequence that never shows the hand, its shape estimated: the start shape is kept for it.
  const std::filesystem::path unseen = WithoutTheHand(*data_, *dir_ / "no_hand_3_4", {3, 4});
  FitDatasetOptions estimate = QuickOptions(unseen, *dir_ / "no_hand_3_4_fit");
  estimate.oracle_shape = false;
  estimate.calibration_candidates = 2;
  estimate.calibration_frames = 2;
  estimate.calibration.shape_evaluations = 8;
  estimate.scale_search = {0.9, 1.0, 1.1};
  estimate.scale_search_frames = 1;
  const FitDatasetReport estimated = FitDataset(testing::DefaultHandModel(), estimate);
  ASSERT_TRUE(estimated.complete);
  EXPECT_EQ(estimated.frames_without_hand, 2);
  const HandShape kept = ReadHandShapeFile(estimate.out / "fit" / "shape_0000003.json");
  EXPECT_EQ(kept.scale, 1.0);
  EXPECT_EQ(kept.finger_lengths.factor, HandShape().finger_lengths.factor);
  EXPECT_EQ(kept.thickness_offset_mm, 0.0);
}

TEST_F(FitDatasetTest, FingersAreNotRestartedWhereSomethingHidesTheHand) {
  // A copy of the data in which a bar 150 mm in front of the hand hides its upper half in frame 2
  // (both cameras), the mask cut where the bar lies, as a forest would leave it.
  const std::filesystem::path data = *dir_ / "occluded";
  std::filesystem::copy(*data_, data, std::filesystem::copy_options::recursive);
  for (int camera : {1, 2}) {
    const std::filesystem::path depth_path = data / DatasetFrameFileName(FrameKind::kDepth, camera, 2);
    const std::filesystem::path mask_path = data / DatasetFrameFileName(FrameKind::kMask, camera, 2);
    cv::Mat depth = ReadDepthPng(depth_path);
    cv::Mat mask = ReadPng(mask_path);
    const cv::Rect hand = cv::boundingRect(mask);
    const cv::Rect bar(hand.x, hand.y, hand.width, hand.height / 2);
    double nearest = 0;
    cv::minMaxLoc(depth(hand), &nearest, nullptr, nullptr, nullptr, mask(hand));
    depth(bar).setTo(nearest - 150);
    mask(bar).setTo(0);
    WriteDepthPng(depth_path, depth);
    WritePng(mask_path, mask);
  }
  FitDatasetOptions options = QuickOptions(data, *dir_ / "occluded_fit");
  options.max_frames = 2;
  options.frame.finger_generations = 2;
  ASSERT_EQ(FitDataset(testing::DefaultHandModel(), options).frames_fitted, 2);
  const nlohmann::json seen = FrameRecord(options.out, 1);
  const nlohmann::json hidden = FrameRecord(options.out, 2);
  const int swarm_generations = options.frame.global_generations + options.frame.swarm.max_generations;
  const int restart_generations = 5 * options.frame.finger_generations;  // thumb and four fingers
  EXPECT_LE(seen.at("start_hidden_fraction").get<double>(), options.finger_restart_max_hidden);
  EXPECT_EQ(seen.at("generations").get<int>(), swarm_generations + restart_generations);
  EXPECT_GT(hidden.at("start_hidden_fraction").get<double>(), 0.3);
  EXPECT_GT(hidden.at("hidden_fraction").get<double>(), 0.3);
  EXPECT_EQ(hidden.at("generations").get<int>(), swarm_generations) << "no finger restarts";
  EXPECT_EQ(hidden.at("fingers_moved").get<int>(), 0);

  // Without the gate the hidden frame's fingers are restarted too.
  options.out = *dir_ / "occluded_fit_ungated";
  options.finger_restart_max_hidden = 1;
  FitDataset(testing::DefaultHandModel(), options);
  EXPECT_EQ(FrameRecord(options.out, 2).at("generations").get<int>(), swarm_generations + restart_generations);

  // One camera: no restarts (finger_restart_min_cameras), unless asked for.
  options.cameras = {1};
  options.max_frames = 1;
  options.out = *dir_ / "one_camera";
  FitDataset(testing::DefaultHandModel(), options);
  EXPECT_EQ(FrameRecord(options.out, 1).at("generations").get<int>(), swarm_generations);
  options.out = *dir_ / "one_camera_restarts";
  options.finger_restart_min_cameras = 1;
  FitDataset(testing::DefaultHandModel(), options);
  EXPECT_EQ(FrameRecord(options.out, 1).at("generations").get<int>(), swarm_generations + restart_generations);
}

// Rendered pixels of the fitted model over the data's hand pixels, frame 1 of camera 1, for a user
// of this thickness fitted from the truth.
double FittedOverDataHandPixels(const std::filesystem::path& dir, double thickness_mm) {
  SynthOptions synth;
  synth.out = dir / "data";
  synth.frames = 1;
  synth.seed = 9;
  synth.camera = testing::SmallNyuCamera(4);
  synth.sensor.thin_width_px /= 4;
  synth.poses.min_depth_mm = 350;
  synth.poses.max_depth_mm = 450;
  synth.user_shape.min_thickness_offset_mm = thickness_mm;
  synth.user_shape.max_thickness_offset_mm = thickness_mm + 1e-6;
  SynthesizeDataset(testing::DefaultHandModel(), synth);
  FitDatasetOptions options = QuickOptions(synth.out, dir / "fit");
  options.cameras = {1};
  options.frame.swarm.max_generations = 1;
  options.frame.simplex.max_evaluations = 60;
  FitDataset(testing::DefaultHandModel(), options);
  const cv::Mat fitted = ReadDepthPng(options.out / DatasetFrameFileName(FrameKind::kSynthDepth, 1, 1));
  const cv::Mat mask = ReadPng(synth.out / DatasetFrameFileName(FrameKind::kMask, 1, 1));
  return static_cast<double>(cv::countNonZero(fitted)) / cv::countNonZero(mask);
}

TEST(FitDataset, FitsEachUserWithTheThicknessOfTheManifest) {
  testing::TempDir dir;
  const double slim = FittedOverDataHandPixels(dir / "slim", 0);
  const double thick = FittedOverDataHandPixels(dir / "thick", 6);
  // A model of the default thickness would cover ~25 % fewer of the thick hand's pixels.
  EXPECT_NEAR(thick / slim, 1.0, 0.08) << "slim " << slim << ", thick " << thick;
}

TEST_F(FitDatasetTest, BadInputsAreClearErrors) {
  FitDatasetOptions options = QuickOptions(*data_, *dir_ / "bad");
  // A start file of 41 numbers.
  {
    std::ofstream out(*dir_ / "init41.txt");
    for (int i = 0; i < 41; ++i) out << "0 ";
    out << "\n";
  }
  options.init = *dir_ / "init41.txt";
  try {
    FitDataset(testing::DefaultHandModel(), options);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("init41.txt"), std::string::npos) << e.what();
  }
  // One start pose, but the second sequence starts at frame 3.
  WritePoseFile(*dir_ / "init1.txt", {PoseCoefficients::Zero()});
  options.init = *dir_ / "init1.txt";
  EXPECT_THROW(FitDataset(testing::DefaultHandModel(), options), Error);
  // Camera 3 is not in the rig.
  options = QuickOptions(*data_, *dir_ / "bad");
  options.cameras = {1, 3};
  try {
    FitDataset(testing::DefaultHandModel(), options);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cameras.json"), std::string::npos) << e.what();
  }
  // A dataset folder without frames.
  options = QuickOptions(*dir_ / "nowhere", *dir_ / "bad");
  options.init = *data_ / "coefficients.txt";
  EXPECT_THROW(FitDataset(testing::DefaultHandModel(), options), Error);
  // Masks asked for but missing; neither masks nor a forest; true shapes asked for but no manifest.
  std::filesystem::create_directories(*dir_ / "nomask");
  for (const char* file : {"depth_1_0000001.png", "coefficients.txt", "cameras.json"}) {
    std::filesystem::copy(*data_ / file, *dir_ / "nomask" / file);
  }
  options = QuickOptions(*dir_ / "nomask", *dir_ / "bad2");
  options.cameras = {1};
  options.init = *data_ / "coefficients.txt";
  options.oracle_shape = false;
  const auto expect_error = [&](const std::string& expected) {
    try {
      FitDataset(testing::DefaultHandModel(), options);
      ADD_FAILURE() << "no error, expected " << expected;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  expect_error("mask_1_0000001.png: is missing (the dataset's masks were asked for)");
  options.dataset_masks = false;
  expect_error("a forest is needed to find the hand masks");
  options.dataset_masks = true;
  options.oracle_shape = true;
  expect_error("manifest.json: holds no users, whose true shapes --oracle-shape takes");
}

// The shapes of fit_report.json, one a sequence.
nlohmann::json ReportedShapes(const std::filesystem::path& out) {
  return nlohmann::json::parse(ReadFileText(out / "fit_report.json")).at("shapes");
}

TEST_F(FitDatasetTest, FitsTheGivenShapeAndTheManifestsOnlyWhenAskedFor) {
  const nlohmann::json manifest = nlohmann::json::parse(ReadFileText(*data_ / "manifest.json"));
  const nlohmann::json& users = manifest.at("users");
  ASSERT_EQ(users.size(), 2u);
  ASSERT_NE(users[0].at("scale").get<double>(), 1.0);
  FitDatasetOptions options = QuickOptions(*data_, *dir_ / "given");
  options.frame.swarm.max_generations = 1;
  options.frame.simplex.max_evaluations = 0;
  options.frame.finger_generations = 0;
  options.oracle_shape = false;
  options.estimate_shape = false;
  options.shape.scale = 1.1;
  options.shape.finger_lengths.factor = {1, 1, 1.2, 1, 1};
  ASSERT_TRUE(FitDataset(testing::DefaultHandModel(), options).complete);
  const nlohmann::json given = ReportedShapes(options.out);
  ASSERT_EQ(given.size(), users.size());
  for (std::size_t u = 0; u < users.size(); ++u) {
    EXPECT_EQ(given[u].at("first_frame"), users[u].at("first_frame"));
    EXPECT_EQ(given[u].at("scale").get<double>(), 1.1);
    EXPECT_EQ(given[u].at("finger_lengths")[2].get<double>(), 1.2);
  }
  EXPECT_EQ(nlohmann::json::parse(ReadFileText(options.out / "fit_report.json")).at("shape_source"), "given");

  options.out = *dir_ / "oracle";
  options.oracle_shape = true;
  ASSERT_TRUE(FitDataset(testing::DefaultHandModel(), options).complete);
  const nlohmann::json oracle = ReportedShapes(options.out);
  for (std::size_t u = 0; u < users.size(); ++u) {
    EXPECT_EQ(oracle[u].at("scale"), users[u].at("scale"));
    EXPECT_EQ(oracle[u].at("finger_lengths"), users[u].at("finger_lengths"));
  }
  EXPECT_EQ(FrameRecord(options.out, 1).at("scale"), users[0].at("scale"));
}

// A shape estimate that takes seconds, not minutes: two frames, one round, a short search.
void QuickCalibration(FitDatasetOptions& options) {
  options.oracle_shape = false;
  options.scale_search = {0.9, 1.0, 1.1};
  options.scale_search_frames = 1;
  options.calibration_candidates = 2;
  options.calibration_frames = 2;
  options.calibration.rounds = 1;
  options.calibration.scale_steps = {-0.1, 0, 0.1};
  options.calibration.global_refit_evaluations = 30;
  options.calibration.shape_evaluations = 12;
  options.calibration.pose_step.swarm.max_generations = 2;
  options.calibration.pose_step.simplex.max_evaluations = 50;
}

TEST_F(FitDatasetTest, EstimatesEachSequencesShapeAndResumesWithIt) {
  FitDatasetOptions options = QuickOptions(*data_, *dir_ / "estimated");
  QuickCalibration(options);
  const FitDatasetReport first = FitDataset(testing::DefaultHandModel(), options);
  ASSERT_TRUE(first.complete);
  EXPECT_EQ(first.shapes_estimated, 2);
  EXPECT_GT(first.calibration_seconds, 0);
  const nlohmann::json report = nlohmann::json::parse(ReadFileText(options.out / "fit_report.json"));
  EXPECT_EQ(report.at("shape_source"), "estimated");
  const nlohmann::json manifest = nlohmann::json::parse(ReadFileText(*data_ / "manifest.json"));
  const auto shape_path = [&](std::size_t user) {
    char name[32];
    std::snprintf(name, sizeof(name), "shape_%07d.json", manifest.at("users")[user].at("first_frame").get<int>());
    return options.out / "fit" / name;
  };
  for (std::size_t u = 0; u < 2; ++u) {
    const int first_frame = manifest.at("users")[u].at("first_frame");
    const HandShape shape = ReadHandShapeFile(shape_path(u));
    EXPECT_EQ(report.at("shapes")[u].at("scale").get<double>(), shape.scale);
    EXPECT_NE(shape.scale, 1.0) << "user " << u << ": estimated, not the start";
    EXPECT_EQ(FrameRecord(options.out, first_frame).at("scale").get<double>(), shape.scale);
  }

  // A rerun after the last frame was lost fits that frame alone with the shape kept beside the
  // frames, and gets the same numbers; so does one that lost a whole sequence but its shape.
  const std::vector<PoseCoefficients> poses = ReadPoseFile(options.out / "coefficients.txt");
  std::filesystem::remove(options.out / "fit" / "frame_0000004.json");
  std::filesystem::remove(options.out / "coefficients.txt");
  const FitDatasetReport resumed = FitDataset(testing::DefaultHandModel(), options);
  EXPECT_EQ(resumed.frames_fitted, 1);
  EXPECT_EQ(resumed.shapes_estimated, 0);
  EXPECT_EQ(ReadPoseFile(options.out / "coefficients.txt"), poses);
  for (int f = 1; f <= 4; ++f) std::filesystem::remove(options.out / "fit" / ("frame_000000" + std::to_string(f) + ".json"));
  std::filesystem::remove(shape_path(1));
  const FitDatasetReport again = FitDataset(testing::DefaultHandModel(), options);
  EXPECT_EQ(again.shapes_estimated, 1);
  EXPECT_EQ(ReadPoseFile(options.out / "coefficients.txt"), poses);

  // A folder whose frames were fitted without an estimate cannot take one.
  std::filesystem::remove(shape_path(0));
  try {
    FitDataset(testing::DefaultHandModel(), options);
    ADD_FAILURE() << "a sequence's frames without its shape were accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("was fitted without an estimated shape"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace handpose
