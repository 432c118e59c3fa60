#include "handpose/synth/synthesize_dataset.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "handpose/core/camera_presets.h"
#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/nyu_joints.h"
#include "handpose/core/nyu_mat_files.h"
#include "handpose/core/png_io.h"
#include "handpose/model/pose_file.h"
#include "handpose/model/scale_finger_lengths.h"
#include "testing/error_of.h"
#include "testing/libhand_model.h"
#include "testing/small_camera.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

// A quarter-resolution NYU camera keeps the datasets tiny.
SynthOptions TinyOptions(const std::filesystem::path& out) {
  SynthOptions options;
  options.out = out;
  options.frames = 5;
  options.cameras = 2;
  options.seed = 11;
  options.camera = testing::SmallNyuCamera(4);
  options.poses.min_depth_mm = 350;
  options.poses.max_depth_mm = 600;
  // The sensor's small-surface limit is in VGA pixels; at a quarter of the resolution it is a quarter.
  options.sensor.thin_width_px /= 4;
  return options;
}

TEST(SynthesizeDataset, WritesTheLayoutWithConsistentGroundTruth) {
  testing::TempDir dir;
  const SynthOptions options = TinyOptions(dir / "data");
  const SynthReport report = SynthesizeDataset(testing::DefaultHandModel(), options);
  EXPECT_EQ(report.frames_written, 10);
  for (const char* file : {"joint_data.mat", "coefficients.txt", "cameras.json", "manifest.json"}) {
    EXPECT_TRUE(std::filesystem::exists(options.out / file)) << file;
  }
  EXPECT_EQ(ReadPoseFile(options.out / "coefficients.txt").size(), 5u);
  const NyuJointData joints = ReadNyuJointData(options.out / kJointDataFileName);
  ASSERT_EQ(joints.joint_uvd.size(), 2u);
  ASSERT_EQ(joints.joint_uvd[0].size(), 5u);
  int keypoints_on_hand = 0, keypoints_in_view = 0, keypoints_explained = 0;
  for (int k = 1; k <= 2; ++k) {
    for (int f = 1; f <= 5; ++f) {
      const cv::Mat depth = ReadDepthPng(options.out / DatasetFrameFileName(FrameKind::kDepth, k, f));
      const cv::Mat mask = ReadPng(options.out / DatasetFrameFileName(FrameKind::kMask, k, f));
      ASSERT_EQ(depth.size(), cv::Size(160, 120));
      ASSERT_EQ(mask.type(), CV_8UC1);
      // Masks agree with depth: every hand pixel has a reading, near the hand's keypoint depths.
      EXPECT_EQ(cv::countNonZero(mask & (depth == 0)), 0);
      const JointFrame& uvd = joints.joint_uvd[static_cast<std::size_t>(k - 1)][static_cast<std::size_t>(f - 1)];
      double low = 0, high = 0;
      cv::minMaxLoc(depth, &low, &high, nullptr, nullptr, mask);
      if (cv::countNonZero(mask) > 0) {
        EXPECT_GT(low, uvd.col(2).minCoeff() - 60);
        EXPECT_LT(high, uvd.col(2).maxCoeff() + 60);
      }
      // Keypoints project onto the hand where it is in view; where not, something nearer hides them
      // (the arm, the other fingers) or the sensor dropped the pixel.
      cv::Mat near_hand;
      cv::dilate(mask, near_hand, cv::Mat::ones(5, 5, CV_8U));
      for (int j : NyuEvaluationJointIndices()) {
        const int u = static_cast<int>(std::lround(uvd(j, 0))), v = static_cast<int>(std::lround(uvd(j, 1)));
        if (u < 0 || v < 0 || u >= 160 || v >= 120) continue;
        ++keypoints_in_view;
        const double seen = depth.at<std::uint16_t>(v, u);
        const bool on_hand = near_hand.at<std::uint8_t>(v, u) > 0;
        keypoints_on_hand += on_hand;
        keypoints_explained += on_hand || seen == 0 || seen < uvd(j, 2) - 10;
      }
    }
  }
  ASSERT_GT(keypoints_in_view, 60);
  EXPECT_GT(keypoints_on_hand, 0.6 * keypoints_in_view);
  EXPECT_GT(keypoints_explained, 0.97 * keypoints_in_view) << "keypoints neither on the hand nor hidden";
}

TEST(SynthesizeDataset, TheSameSeedGivesIdenticalFilesAndAResumeFillsTheGap) {
  testing::TempDir dir;
  const SynthOptions a = TinyOptions(dir / "a");
  SynthOptions b = TinyOptions(dir / "b");
  SynthesizeDataset(testing::DefaultHandModel(), a);
  SynthesizeDataset(testing::DefaultHandModel(), b);
  for (const auto& entry : std::filesystem::directory_iterator(a.out)) {
    EXPECT_EQ(ReadFileText(entry.path()), ReadFileText(b.out / entry.path().filename())) << entry.path().filename();
  }
  const std::filesystem::path lost = b.out / DatasetFrameFileName(FrameKind::kDepth, 2, 2);
  std::filesystem::remove(lost);
  const SynthReport resumed = SynthesizeDataset(testing::DefaultHandModel(), b);
  EXPECT_EQ(resumed.frames_written, 1);
  EXPECT_EQ(ReadFileText(lost), ReadFileText(a.out / lost.filename()));
  // A frame file damaged after it was written is made again, not kept.
  const std::filesystem::path cut = b.out / DatasetFrameFileName(FrameKind::kMask, 1, 1);
  testing::WriteTruncatedCopy(a.out / cut.filename(), cut, 60);
  EXPECT_EQ(SynthesizeDataset(testing::DefaultHandModel(), b).frames_written, 1);
  EXPECT_EQ(ReadFileText(cut), ReadFileText(a.out / cut.filename()));
  SynthOptions other = TinyOptions(dir / "c");
  other.seed = 12;
  SynthesizeDataset(testing::DefaultHandModel(), other);
  EXPECT_NE(ReadFileText(other.out / "coefficients.txt"), ReadFileText(a.out / "coefficients.txt"));
}

TEST(SynthesizeDataset, ShardsThenTheirMergeGiveTheFilesOfOneRun) {
  testing::TempDir dir;
  SynthOptions whole = TinyOptions(dir / "whole");
  whole.users = 2;
  whole.color = true;
  const SynthReport one = SynthesizeDataset(testing::DefaultHandModel(), whole);
  SynthOptions shard = whole;
  shard.out = dir / "sharded";
  shard.shards = 3;
  EXPECT_EQ(SynthShardFrames(5, 1, 3).end, 1);
  EXPECT_EQ(SynthShardFrames(5, 2, 3).first, 1);
  EXPECT_EQ(SynthShardFrames(5, 3, 3).end, 5);
  for (int k : {3, 1}) {
    shard.shard = k;
    const SynthReport part = SynthesizeDataset(testing::DefaultHandModel(), shard);
    EXPECT_FALSE(part.complete);
    EXPECT_EQ(part.frames_written, 2 * (SynthShardFrames(5, k, 3).end - SynthShardFrames(5, k, 3).first));
  }
  EXPECT_FALSE(std::filesystem::exists(shard.out / "manifest.json"));  // the merge's
  SynthOptions merge = shard;
  merge.merge_shards = true;
  const auto merge_error = [&] { return testing::ErrorOf([&] { SynthesizeDataset(testing::DefaultHandModel(), merge); }); };
  EXPECT_NE(merge_error().find("shard 2/3 (frames 2-3) lacks 2 frames, the first 2"), std::string::npos) << merge_error();
  shard.shard = 2;
  SynthesizeDataset(testing::DefaultHandModel(), shard);
  const SynthReport merged = SynthesizeDataset(testing::DefaultHandModel(), merge);
  EXPECT_TRUE(merged.complete);
  EXPECT_EQ(merged.frames_written, 0);
  EXPECT_EQ(merged.mean_hand_pixels, one.mean_hand_pixels);
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(whole.out)) {
    EXPECT_EQ(ReadFileText(entry.path()), ReadFileText(shard.out / entry.path().filename())) << entry.path().filename();
    ++files;
  }
  EXPECT_EQ(files, 5u * 2 * 3 + 5);  // depth, mask and colour; the summary files and the recipe
  // A damaged frame is named too.
  testing::WriteTruncatedCopy(whole.out / DatasetFrameFileName(FrameKind::kRgb, 2, 5),
                              shard.out / DatasetFrameFileName(FrameKind::kRgb, 2, 5), 60);
  EXPECT_NE(merge_error().find("shard 3/3 (frames 4-5) lacks 1 frame, the first 5"), std::string::npos) << merge_error();
}

// The report of a resumed run is the uninterrupted run's, but for the frames it wrote: the hand
// pixels are counted over the frames it kept too (a run killed and rerun, or rerun when done).
TEST(SynthesizeDataset, AResumedRunReportsTheHandPixelsOfEveryFrame) {
  testing::TempDir dir;
  SynthOptions options = TinyOptions(dir / "data");
  options.frames = 3;
  const SynthReport whole = SynthesizeDataset(testing::DefaultHandModel(), options);
  ASSERT_GT(whole.mean_hand_pixels, 0);
  std::filesystem::remove(options.out / DatasetFrameFileName(FrameKind::kMask, 2, 3));
  const SynthReport resumed = SynthesizeDataset(testing::DefaultHandModel(), options);
  EXPECT_EQ(resumed.frames_written, 1);
  EXPECT_EQ(resumed.mean_hand_pixels, whole.mean_hand_pixels);
  const SynthReport done = SynthesizeDataset(testing::DefaultHandModel(), options);
  EXPECT_EQ(done.frames_written, 0);
  EXPECT_EQ(done.mean_hand_pixels, whole.mean_hand_pixels);
}

TEST(SynthesizeDataset, AResumeIntoAFolderOfOtherSettingsIsRefusedAndLeavesItsFrames) {
  testing::TempDir dir;
  SynthOptions options = TinyOptions(dir / "a");
  options.frames = 2;
  SynthesizeDataset(testing::DefaultHandModel(), options);
  const std::filesystem::path frame = options.out / DatasetFrameFileName(FrameKind::kDepth, 1, 1);
  const std::string original = ReadFileText(frame);

  SynthOptions other_seed = options;
  other_seed.seed = 12;
  EXPECT_THROW(SynthesizeDataset(testing::DefaultHandModel(), other_seed), Error);
  FingerLengths longer_fingers;
  longer_fingers.factor.fill(1.1);
  EXPECT_THROW(SynthesizeDataset(ScaleFingerLengths(testing::DefaultHandModel(), longer_fingers), options), Error);
  SynthOptions without_background = options;
  without_background.sensor.zero_background = true;
  EXPECT_THROW(SynthesizeDataset(testing::DefaultHandModel(), without_background), Error);
  EXPECT_EQ(ReadFileText(frame), original);
  // The same settings resume.
  EXPECT_EQ(SynthesizeDataset(testing::DefaultHandModel(), options).frames_written, 0);

  // Frames of unknown settings (no recipe) are not resumed into either.
  std::filesystem::remove(options.out / "synth_recipe.json");
  EXPECT_THROW(SynthesizeDataset(testing::DefaultHandModel(), options), Error);
  EXPECT_EQ(ReadFileText(frame), original);
}

TEST(SynthesizeDataset, ThickerUsersShowMoreHandPixelsInTheSamePoses) {
  testing::TempDir dir;
  SynthOptions slim = TinyOptions(dir / "slim");
  slim.cameras = 1;
  SynthOptions thick = slim;
  thick.out = dir / "thick";
  thick.user_shape.min_thickness_offset_mm = 4;
  thick.user_shape.max_thickness_offset_mm = 6;
  const SynthReport slim_report = SynthesizeDataset(testing::DefaultHandModel(), slim);
  const SynthReport thick_report = SynthesizeDataset(testing::DefaultHandModel(), thick);
  EXPECT_EQ(ReadFileText(slim.out / "coefficients.txt"), ReadFileText(thick.out / "coefficients.txt"));
  EXPECT_EQ(slim_report.users[0].thickness_offset_mm, 0);
  EXPECT_GE(thick_report.users[0].thickness_offset_mm, 4);
  EXPECT_LE(thick_report.users[0].thickness_offset_mm, 6);
  EXPECT_GT(thick_report.mean_hand_pixels, 1.1 * slim_report.mean_hand_pixels);
  EXPECT_GT(thick_report.users[0].arm.wrist_radius_mm, slim_report.users[0].arm.wrist_radius_mm);
}

TEST(SynthesizeDataset, AWristMarginExtendsTheMasksPastTheCreaseOnly) {
  testing::TempDir dir;
  SynthOptions cut = TinyOptions(dir / "cut");
  cut.cameras = 1;
  SynthOptions margin = cut;
  margin.out = dir / "margin";
  margin.wrist_margin_mm = 15;
  SynthesizeDataset(testing::DefaultHandModel(), cut);
  SynthesizeDataset(testing::DefaultHandModel(), margin);
  long cut_pixels = 0, margin_pixels = 0;
  for (int f = 1; f <= cut.frames; ++f) {
    const cv::Mat a = ReadPng(cut.out / DatasetFrameFileName(FrameKind::kMask, 1, f));
    const cv::Mat b = ReadPng(margin.out / DatasetFrameFileName(FrameKind::kMask, 1, f));
    EXPECT_EQ(cv::countNonZero(a & ~b), 0) << "frame " << f << ": the margin only adds";
    EXPECT_EQ(ReadFileText(cut.out / DatasetFrameFileName(FrameKind::kDepth, 1, f)),
              ReadFileText(margin.out / DatasetFrameFileName(FrameKind::kDepth, 1, f)))
        << "frame " << f << ": the depth is the same";
    cut_pixels += cv::countNonZero(a);
    margin_pixels += cv::countNonZero(b);
  }
  EXPECT_GT(margin_pixels, cut_pixels);
  EXPECT_EQ(nlohmann::json::parse(ReadFileText(margin.out / "manifest.json")).at("wrist_margin_mm"), 15.0);
  margin.wrist_margin_mm = -1;
  EXPECT_THROW(margin.Check(), Error);
}

// How many frames' hand root (the position coefficients) falls outside the inner 70 % of some
// camera's image.
int FramesWithTheHandOutOfSomeView(const SynthOptions& options) {
  int out_of_view = 0;
  for (const PoseCoefficients& pose : ReadPoseFile(options.out / "coefficients.txt")) {
    bool seen_by_all = true;
    for (int k = 1; k <= options.cameras; ++k) {
      const Camera camera = SynthCamera(options.camera, k);
      const Eigen::Vector3d uvd =
          XyzToUvd(camera.intrinsics, camera.camera_to_reference.inverse() * Eigen::Vector3d(pose.head<3>()));
      seen_by_all = seen_by_all && uvd.x() >= 0.15 * camera.intrinsics.width && uvd.x() <= 0.85 * camera.intrinsics.width &&
                    uvd.y() >= 0.15 * camera.intrinsics.height && uvd.y() <= 0.85 * camera.intrinsics.height;
    }
    out_of_view += seen_by_all ? 0 : 1;
  }
  return out_of_view;
}

TEST(SynthesizeDataset, AMultiCameraSequenceKeepsTheHandInEveryView) {
  testing::TempDir dir;
  SynthOptions options = TinyOptions(dir / "every");
  options.cameras = 3;
  options.frames = 16;
  options.sequence = true;
  options.poses.keyframe_interval = 2;
  options.poses.min_depth_mm = 300;
  options.poses.max_depth_mm = 1500;
  SynthesizeDataset(testing::DefaultHandModel(), options);
  EXPECT_EQ(FramesWithTheHandOutOfSomeView(options), 0);
  for (int f = 1; f <= options.frames; ++f) {
    for (int k = 1; k <= 3; ++k) {
      EXPECT_GT(cv::countNonZero(ReadPng(options.out / DatasetFrameFileName(FrameKind::kMask, k, f))), 0)
          << "camera " << k << ", frame " << f;
    }
  }
  // Placed for camera 1 alone, the same motion leaves the side cameras' views.
  options.out = dir / "first";
  options.hand_in_every_view = false;
  SynthesizeDataset(testing::DefaultHandModel(), options);
  EXPECT_GT(FramesWithTheHandOutOfSomeView(options), 0);
}

TEST(SynthesizeDataset, TwoHandsApartEachWithItsTruthSideAndMask) {
  testing::TempDir dir;
  SynthOptions options = TinyOptions(dir / "two");
  options.cameras = 1;
  options.frames = 4;
  options.users = 2;
  options.hands = 2;
  options.min_hand_gap_mm = 120;
  SynthesizeDataset(testing::DefaultHandModel(), options);
  const nlohmann::json manifest = nlohmann::json::parse(ReadFileText(options.out / "manifest.json"));
  EXPECT_EQ(manifest.at("hands"), 2);
  EXPECT_EQ(manifest.at("second_hand").at("side"), "left");
  const NyuJointData first = ReadNyuJointData(options.out / kJointDataFileName);
  const NyuJointData second = ReadNyuJointData(options.out / "joint_data_hand2.mat");
  ASSERT_EQ(second.joint_uvd[0].size(), 4u);
  const std::vector<PoseCoefficients> second_poses = ReadPoseFile(options.out / "coefficients_hand2.txt");
  ASSERT_EQ(second_poses.size(), 4u);
  const std::vector<PoseCoefficients> first_poses = ReadPoseFile(options.out / "coefficients.txt");
  for (int f = 0; f < 4; ++f) {
    // The right hand's root left of the camera's axis, the left hand's right of it, 120 mm apart.
    EXPECT_LT(first_poses[static_cast<std::size_t>(f)][coeff::kPositionX], -60) << f;
    EXPECT_GT(second_poses[static_cast<std::size_t>(f)][coeff::kPositionX], 60) << f;
    const cv::Mat mask = ReadPng(options.out / DatasetFrameFileName(FrameKind::kMask, 1, f + 1));
    // Each hand's palm centre lies in the mask where it is in view: both hands are drawn and masked.
    int palms_in_mask = 0, palms_in_view = 0;
    for (const NyuJointData* truth : {&first, &second}) {
      const JointFrame& uvd = truth->joint_uvd[0][static_cast<std::size_t>(f)];
      const int palm = NyuEvaluationJointIndices().back();
      const int u = static_cast<int>(std::lround(uvd(palm, 0))), v = static_cast<int>(std::lround(uvd(palm, 1)));
      if (u < 2 || v < 2 || u >= 158 || v >= 118) continue;
      ++palms_in_view;
      cv::Mat near;
      cv::dilate(mask, near, cv::Mat::ones(5, 5, CV_8U));
      palms_in_mask += near.at<std::uint8_t>(v, u) > 0;
    }
    EXPECT_EQ(palms_in_mask, palms_in_view) << "frame " << f + 1;
  }
  // One hand's recipe is another folder's: a two-hand run does not resume a one-hand one.
  SynthOptions one = options;
  one.hands = 1;
  EXPECT_NE(testing::ErrorOf([&] { SynthesizeDataset(testing::DefaultHandModel(), one); }).find("other settings"),
            std::string::npos);
}

TEST(SynthesizeDataset, TheSecondHandLeavesTheViewOnceAndComesBack) {
  testing::TempDir dir;
  SynthOptions options = TinyOptions(dir / "away");
  options.cameras = 1;
  options.frames = 24;
  options.sequence = true;
  options.hands = 2;
  options.second_hand_away_share = 0.5;
  SynthesizeDataset(testing::DefaultHandModel(), options);
  const NyuJointData second = ReadNyuJointData(options.out / "joint_data_hand2.mat");
  const int palm = NyuEvaluationJointIndices().back();
  // Out of view: its palm beyond the image's right edge (the left hand leaves away from the right).
  std::vector<bool> out;
  for (const JointFrame& uvd : second.joint_uvd[0]) out.push_back(uvd(palm, 0) >= options.camera.width);
  const int frames_out = static_cast<int>(std::count(out.begin(), out.end(), true));
  EXPECT_GE(frames_out, 3);
  EXPECT_LE(frames_out, 12);
  EXPECT_FALSE(out.front() && out.back()) << "it comes back, or had not left yet";
  // One absence: the frames out of view are contiguous.
  const auto first_out = std::find(out.begin(), out.end(), true);
  const auto last_out = std::find(out.rbegin(), out.rend(), true).base();
  EXPECT_EQ(std::count(first_out, last_out, false), 0);
  // The first hand stays.
  const NyuJointData first = ReadNyuJointData(options.out / kJointDataFileName);
  for (const JointFrame& uvd : first.joint_uvd[0]) EXPECT_LT(uvd(palm, 0), options.camera.cx);
}

TEST(SynthesizeDataset, BadOptionsAndUnwritableOutputAreErrors) {
  testing::TempDir dir;
  SynthOptions options = TinyOptions(dir / "x");
  options.frames = 0;
  EXPECT_THROW(SynthesizeDataset(testing::DefaultHandModel(), options), Error);
  options = TinyOptions(dir / "x");
  options.cameras = 4;
  EXPECT_THROW(SynthesizeDataset(testing::DefaultHandModel(), options), Error);
  testing::WriteBytes(dir / "file", "not a folder");
  options = TinyOptions(dir / "file" / "data");
  EXPECT_THROW(SynthesizeDataset(testing::DefaultHandModel(), options), Error);
}

}  // namespace
}  // namespace handpose
