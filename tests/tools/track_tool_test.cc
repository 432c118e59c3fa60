// track as a user runs it: synth -> train-forest -> train-convnet -> track -> evaluate on a tiny
// synthetic sequence; one line of poses.jsonl a frame; a frame that cannot be read gets its own line
// and the run goes on; a missing model stops the run before anything is written.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "handpose/core/file_io.h"
#include "handpose/ik/pose_record.h"
#include "handpose/model/mirror_pose_coefficients.h"
#include "handpose/model/pose_file.h"
#include "testing/temp_dir.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

using testing::RunTool;

class TrackToolTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<testing::TempDir>();
    const auto train = RunTool("synth", "--out " + Path("train") + " --frames 12 --users 2 --seed 1");
    ASSERT_EQ(train.exit_code, 0) << train.stderr_text;
    const auto sequence = RunTool("synth", "--out " + Path("sequence") + " --frames 4 --sequence --seed 2");
    ASSERT_EQ(sequence.exit_code, 0) << sequence.stderr_text;
    const auto forest = RunTool("train-forest", "--data " + Path("train") + " --out " + Path("forest.bin") +
                                                    " --trees 1 --height 8 --candidates 200 --pixels-per-image 200");
    ASSERT_EQ(forest.exit_code, 0) << forest.stderr_text;
    const auto convnet = RunTool("train-convnet", "--data " + Path("train") + " --val " + Path("sequence") + " --out " +
                                                      Path("convnet.bin") + " --arch small --batch 4 --epochs 1");
    ASSERT_EQ(convnet.exit_code, 0) << convnet.stderr_text;
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static std::string Path(const std::string& name) { return (*dir_ / name).string(); }
  static std::string Models() {
    return "--forest " + Path("forest.bin") + " --convnet " + Path("convnet.bin") + " --particles 8 --generations 5 ";
  }

  static std::unique_ptr<testing::TempDir> dir_;
};

std::unique_ptr<testing::TempDir> TrackToolTest::dir_;

int CountLines(const std::string& text) {
  std::istringstream lines(text);
  int count = 0;
  for (std::string line; std::getline(lines, line);) count += line.empty() ? 0 : 1;
  return count;
}

TEST_F(TrackToolTest, WritesALinePerFrameThePicturesAndAReportThatEvaluateReads) {
  const auto result = RunTool("track", Models() + "--input " + Path("sequence") + " --out " + Path("poses.jsonl") +
                                           " --viz " + Path("viz") + " --report " + Path("report.json"));
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_NE(result.stdout_text.find("4 frames"), std::string::npos) << result.stdout_text;
  EXPECT_EQ(CountLines(ReadFileText(Path("poses.jsonl"))), 4);
  EXPECT_FALSE(std::filesystem::exists(Path("poses.jsonl.partial")));
  const std::vector<PoseRecord> records = ReadPoseRecords(Path("poses.jsonl"));
  for (int f = 0; f < 4; ++f) EXPECT_EQ(records[static_cast<std::size_t>(f)].frame, f + 1);
  for (int f = 1; f <= 4; ++f) {
    char name[32];
    std::snprintf(name, sizeof(name), "track_%07d.png", f);
    EXPECT_TRUE(std::filesystem::exists(*dir_ / "viz" / name)) << name;
  }
  const nlohmann::json report = nlohmann::json::parse(ReadFileText(Path("report.json")));
  EXPECT_EQ(report.at("frames"), 4);
  const int tracked = report.at("tracked").get<int>();
  EXPECT_EQ(tracked + static_cast<int>(report.at("missing").size()), 4);
  if (tracked > 0) {
    for (const char* stage : {"forest", "mask", "convnet", "ik", "total"}) {
      EXPECT_TRUE(report.at("timings_ms").contains(stage)) << stage;
    }
  }
  const auto evaluation = RunTool("evaluate", "joints --truth " + Path("sequence/joint_data.mat") + " --pred " +
                                                  Path("poses.jsonl") + " --report " + Path("evaluation.json"));
  ASSERT_EQ(evaluation.exit_code, 0) << evaluation.stderr_text;
  const nlohmann::json scores = nlohmann::json::parse(ReadFileText(Path("evaluation.json")));
  EXPECT_EQ(scores.at("predictions")[0].at("frames"), 4);
}

// Without --forest and --convnet, track finds the models in HANDPOSE_MODEL_DIR (core/find_model_file.h);
// a folder without them is one error line naming it. The report carries the depth agreement.
TEST_F(TrackToolTest, TheModelFolderReplacesTheFlagsAndTheReportSaysHowWellTheModelExplainsTheDepth) {
  std::filesystem::create_directories(*dir_ / "models");
  std::filesystem::copy_file(Path("forest.bin"), *dir_ / "models" / "forest.bin");
  const auto converted = RunTool("convert-convnet", "--in " + Path("convnet.bin") + " --out " + Path("models/convnet.bin"));
  ASSERT_EQ(converted.exit_code, 0) << converted.stderr_text;
  setenv("HANDPOSE_MODEL_DIR", Path("models").c_str(), 1);
  const auto found = RunTool("track", "--particles 8 --generations 5 --input " + Path("sequence") + " --out " +
                                          Path("found.jsonl") + " --report " + Path("found.json"));
  std::filesystem::create_directories(*dir_ / "empty");
  setenv("HANDPOSE_MODEL_DIR", Path("empty").c_str(), 1);
  const auto none = RunTool("track", "--input " + Path("sequence") + " --out " + Path("none.jsonl"));
  unsetenv("HANDPOSE_MODEL_DIR");
  ASSERT_EQ(found.exit_code, 0) << found.stderr_text;
  EXPECT_NE(found.stderr_text.find(Path("models/convnet.bin")), std::string::npos) << found.stderr_text;
  EXPECT_EQ(ReadPoseRecords(Path("found.jsonl")).size(), 4u);
  const nlohmann::json report = nlohmann::json::parse(ReadFileText(Path("found.json")));
  // The tiny models find the hand in every frame of this sequence, so every frame is scored.
  ASSERT_EQ(report.at("tracked"), 4);
  const nlohmann::json& agreement = report.at("depth_agreement");
  EXPECT_EQ(agreement.at("frames"), 4);
  EXPECT_EQ(agreement.at("per_frame").size(), 4u);
  EXPECT_EQ(agreement.at("tolerance_mm"), 10.0);
  const double within = agreement.at("mean").at("within_10mm").get<double>();
  EXPECT_GE(within, 0.0);
  EXPECT_LE(within, 1.0);
  EXPECT_NE(found.stdout_text.find("no ground truth"), std::string::npos) << found.stdout_text;
  EXPECT_NE(none.exit_code, 0);
  EXPECT_NE(none.stderr_text.find("HANDPOSE_MODEL_DIR=" + Path("empty") + " holds no forest.bin"), std::string::npos)
      << none.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(Path("none.jsonl")));
}

TEST_F(TrackToolTest, TheFullyConnectedWeightsPrecisionIsAnOption) {
  for (const std::string precision : {"fp32", "bf16", "int8"}) {
    const auto result = RunTool("track", Models() + "--input " + Path("sequence") + " --out " + Path(precision + ".jsonl") +
                                             " --fc-precision " + precision);
    ASSERT_EQ(result.exit_code, 0) << precision << ": " << result.stderr_text;
    EXPECT_EQ(ReadPoseRecords(Path(precision + ".jsonl")).size(), 4u) << precision;
  }
  const auto bad = RunTool("track", Models() + "--input " + Path("sequence") + " --out " + Path("fp16.jsonl") +
                                        " --fc-precision fp16");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(Path("fp16.jsonl")));
}

TEST_F(TrackToolTest, AnEnsembleOfOneNetworkTwiceTracksAsTheNetworkAlone) {
  // The mean of two equal heat maps is the map itself, to the bit: the same poses.
  const auto alone = RunTool("track", Models() + "--input " + Path("sequence") + " --out " + Path("alone.jsonl"));
  ASSERT_EQ(alone.exit_code, 0) << alone.stderr_text;
  const auto twice = RunTool("track", Models() + "--convnet " + Path("convnet.bin") + " --input " + Path("sequence") +
                                          " --out " + Path("twice.jsonl"));
  ASSERT_EQ(twice.exit_code, 0) << twice.stderr_text;
  const std::vector<PoseRecord> a = ReadPoseRecords(Path("alone.jsonl")), b = ReadPoseRecords(Path("twice.jsonl"));
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t f = 0; f < a.size(); ++f) {
    ASSERT_EQ(a[f].has_pose, b[f].has_pose) << f;
    if (a[f].has_pose) {
      EXPECT_EQ(a[f].coefficients, b[f].coefficients) << f;
    }
  }
}

TEST_F(TrackToolTest, GivenKeypointsReplaceTheNetworksAndFramesBeyondThemGetTheirOwnLine) {
  const auto result = RunTool("track", Models() + "--input " + Path("sequence") + " --out " + Path("given.jsonl") +
                                           " --keypoints " + Path("sequence/joint_data.mat"));
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const auto evaluation = RunTool("evaluate", "joints --truth " + Path("sequence/joint_data.mat") + " --pred " +
                                                  Path("given.jsonl") + " --report " + Path("given.json"));
  ASSERT_EQ(evaluation.exit_code, 0) << evaluation.stderr_text;
  const nlohmann::json scores = nlohmann::json::parse(ReadFileText(Path("given.json"))).at("predictions")[0];
  EXPECT_EQ(scores.at("missing_frames"), 0);
  EXPECT_LT(scores.at("mean_error_px").get<double>(), 8.0) << "the IK fitted to the true keypoints";

  // The same with the depth refinement: every frame refined and timed, no worse in 3D.
  const auto refined = RunTool("track", Models() + "--input " + Path("sequence") + " --out " + Path("refined.jsonl") +
                                            " --keypoints " + Path("sequence/joint_data.mat") +
                                            " --refine-weight 200 --refine-silhouette 100 --refine-tolerance 20" +
                                            " --report " + Path("refined_track.json"));
  ASSERT_EQ(refined.exit_code, 0) << refined.stderr_text;
  const nlohmann::json track_report = nlohmann::json::parse(ReadFileText(Path("refined_track.json")));
  EXPECT_TRUE(track_report.at("timings_ms").contains("refine")) << track_report.dump();
  ASSERT_EQ(RunTool("evaluate", "joints --truth " + Path("sequence/joint_data.mat") + " --pred " +
                                    Path("refined.jsonl") + " --report " + Path("refined.json"))
                .exit_code,
            0);
  const nlohmann::json refined_scores = nlohmann::json::parse(ReadFileText(Path("refined.json"))).at("predictions")[0];
  EXPECT_EQ(refined_scores.at("missing_frames"), 0);
  EXPECT_LT(refined_scores.at("mean_error_mm").get<double>(), scores.at("mean_error_mm").get<double>() + 2.0);
  EXPECT_NE(RunTool("track", Models() + "--input " + Path("sequence") + " --out " + Path("never.jsonl") +
                                 " --refine-weight -1")
                .exit_code,
            0);

  // A keypoint refiner (any network of the 14 maps runs as one): a line a frame, its stage timed.
  const auto cascade = RunTool("track", Models() + "--input " + Path("sequence") + " --out " + Path("cascade.jsonl") +
                                            " --refiner " + Path("convnet.bin") + " --report " + Path("cascade.json"));
  ASSERT_EQ(cascade.exit_code, 0) << cascade.stderr_text;
  EXPECT_EQ(CountLines(ReadFileText(Path("cascade.jsonl"))), 4);
  const nlohmann::json cascade_report = nlohmann::json::parse(ReadFileText(Path("cascade.json")));
  if (cascade_report.at("tracked").get<int>() > 0) {
    EXPECT_TRUE(cascade_report.at("timings_ms").contains("keypoint_refiner")) << cascade_report.dump();
  }
  const auto no_refiner = RunTool("track", Models() + "--input " + Path("sequence") + " --out " + Path("never.jsonl") +
                                               " --refiner " + Path("none.bin"));
  EXPECT_NE(no_refiner.exit_code, 0);
  EXPECT_NE(no_refiner.stderr_text.find("none.bin"), std::string::npos) << no_refiner.stderr_text;

  // A joint text file of two frames (14 x u v d a line): frames 3 and 4 have none.
  std::string two_frames;
  for (int f = 0; f < 2; ++f) {
    for (int j = 0; j < 14; ++j) two_frames += "300 200 700 ";
    two_frames += "\n";
  }
  WriteFileAtomically(Path("two_frames.txt"), two_frames);
  const auto short_file = RunTool("track", Models() + "--input " + Path("sequence") + " --out " + Path("short.jsonl") +
                                               " --keypoints " + Path("two_frames.txt"));
  ASSERT_EQ(short_file.exit_code, 0) << short_file.stderr_text;
  const std::vector<PoseRecord> records = ReadPoseRecords(Path("short.jsonl"));
  ASSERT_EQ(records.size(), 4u);
  EXPECT_FALSE(records[2].has_pose);
  EXPECT_NE(records[2].note.find("two_frames.txt has no keypoints for frame 3"), std::string::npos) << records[2].note;

  const auto missing = RunTool("track", Models() + "--input " + Path("sequence") + " --out " + Path("never.jsonl") +
                                            " --keypoints " + Path("none.mat"));
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.stderr_text.find("none.mat"), std::string::npos) << missing.stderr_text;
}

TEST_F(TrackToolTest, ABadFrameGetsItsOwnLineAndAMissingModelStopsTheRun) {
  std::filesystem::create_directories(*dir_ / "damaged");
  for (int f = 1; f <= 3; ++f) {
    char name[32];
    std::snprintf(name, sizeof(name), "depth_1_%07d.png", f);
    std::filesystem::copy_file(*dir_ / "sequence" / name, *dir_ / "damaged" / name);
  }
  testing::WriteTruncatedCopy(*dir_ / "sequence" / "depth_1_0000001.png", *dir_ / "damaged" / "depth_1_0000002.png", 100);
  const auto result = RunTool("track", Models() + "--input " + Path("damaged") + " --out " + Path("damaged.jsonl"));
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_NE(result.stderr_text.find("depth_1_0000002.png"), std::string::npos) << result.stderr_text;
  const std::vector<PoseRecord> records = ReadPoseRecords(Path("damaged.jsonl"));
  ASSERT_EQ(records.size(), 3u);
  EXPECT_FALSE(records[1].has_pose);
  EXPECT_NE(records[1].note.find("depth_1_0000002.png"), std::string::npos) << records[1].note;

  const auto missing = RunTool("track", "--forest " + Path("forest.bin") + " --convnet " + Path("nothing.bin") +
                                            " --input " + Path("sequence") + " --out " + Path("never.jsonl"));
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.stderr_text.find("nothing.bin"), std::string::npos) << missing.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(Path("never.jsonl")));
  EXPECT_FALSE(std::filesystem::exists(Path("never.jsonl.partial")));

  const auto wrong = RunTool("track", "--forest " + Path("convnet.bin") + " --convnet " + Path("convnet.bin") +
                                          " --input " + Path("sequence") + " --out " + Path("never.jsonl"));
  EXPECT_EQ(wrong.exit_code, 1);
  EXPECT_NE(wrong.stderr_text.find("convnet.bin"), std::string::npos) << wrong.stderr_text;
}

// An output that cannot be written is found before any frame is tracked, and an output that is a
// symbolic link or a device is written through it.
TEST_F(TrackToolTest, OutputsAreCheckedFirstAndLinksAndDevicesAreWrittenThrough) {
  std::filesystem::create_directories(*dir_ / "a_folder");
  const auto folder = RunTool("track", Models() + "--input " + Path("sequence") + " --out " + Path("a_folder"));
  EXPECT_EQ(folder.exit_code, 1);
  EXPECT_NE(folder.stderr_text.find("a_folder: is a directory"), std::string::npos) << folder.stderr_text;
  EXPECT_EQ(folder.stdout_text.find("frames"), std::string::npos) << "no frame may be tracked: " << folder.stdout_text;
  EXPECT_FALSE(std::filesystem::exists(Path("a_folder.partial")));
  const auto report = RunTool("track", Models() + "--input " + Path("sequence") + " --out " + Path("r.jsonl") +
                                           " --report " + Path("a_folder"));
  EXPECT_EQ(report.exit_code, 1);
  EXPECT_FALSE(std::filesystem::exists(Path("r.jsonl"))) << "nothing is written when an output is bad";

  testing::WriteBytes(*dir_ / "real.jsonl", "old\n");
  std::filesystem::create_symlink(*dir_ / "real.jsonl", *dir_ / "link.jsonl");
  const auto linked = RunTool("track", Models() + "--input " + Path("sequence") + " --out " + Path("link.jsonl") +
                                           " --report /dev/null --no-depth-agreement");
  ASSERT_EQ(linked.exit_code, 0) << linked.stderr_text;
  EXPECT_TRUE(std::filesystem::is_symlink(*dir_ / "link.jsonl"));
  EXPECT_EQ(ReadPoseRecords(Path("real.jsonl")).size(), 4u);
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
}

// A left hand: synth --side left mirrors the model and every pose; track --side left tracks it with
// the mirrored model; --hands 2 gives each hand an id and the report a summary per hand, and evaluate
// scores one hand of such a file.
TEST_F(TrackToolTest, LeftHandsAndSeveralHandsCarryTheirSideAndIdIntoThePosesTheReportAndTheEvaluation) {
  const auto left = RunTool("synth", "--out " + Path("left") + " --frames 4 --sequence --seed 2 --side left");
  ASSERT_EQ(left.exit_code, 0) << left.stderr_text;
  EXPECT_EQ(nlohmann::json::parse(ReadFileText(Path("left/manifest.json"))).at("side"), "left");
  const std::vector<PoseCoefficients> right_poses = ReadPoseFile(Path("sequence/coefficients.txt"));
  const std::vector<PoseCoefficients> left_poses = ReadPoseFile(Path("left/coefficients.txt"));
  ASSERT_EQ(left_poses.size(), 4u);
  for (std::size_t f = 0; f < 4; ++f) EXPECT_EQ(left_poses[f], MirrorPoseCoefficients(right_poses[f])) << f;

  const auto tracked = RunTool("track", Models() + "--input " + Path("left") + " --side left --out " + Path("left.jsonl"));
  ASSERT_EQ(tracked.exit_code, 0) << tracked.stderr_text;
  int poses = 0;
  for (const PoseRecord& record : ReadPoseRecords(Path("left.jsonl"))) {
    if (!record.has_pose) continue;
    ++poses;
    EXPECT_EQ(record.side, HandSide::kLeft) << "frame " << record.frame;
  }
  EXPECT_GT(poses, 0);

  const auto two = RunTool("track", Models() + "--input " + Path("sequence") + " --hands 2 --out " + Path("two.jsonl") +
                                        " --report " + Path("two.json") + " --viz " + Path("two-viz"));
  ASSERT_EQ(two.exit_code, 0) << two.stderr_text;
  const std::vector<PoseRecord> records = ReadPoseRecords(Path("two.jsonl"));
  std::set<int> ids;
  for (const PoseRecord& record : records) {
    if (record.has_pose) ids.insert(record.hand);
  }
  ASSERT_FALSE(ids.empty());
  EXPECT_EQ(*ids.begin(), 1) << "the first hand seen is hand 1";
  const nlohmann::json report = nlohmann::json::parse(ReadFileText(Path("two.json")));
  ASSERT_EQ(report.at("hands").size(), ids.size());
  EXPECT_EQ(report.at("hands")[0].at("hand"), 1);
  EXPECT_EQ(report.at("hands")[0].at("side"), "right");
  EXPECT_TRUE(std::filesystem::exists(*dir_ / "two-viz" / "track_0000001.png"));
  const auto one_hand = RunTool("evaluate", "joints --truth " + Path("sequence/joint_data.mat") + " --pred " +
                                                Path("two.jsonl") + " --pred-hand 1 --report " + Path("hand1.json"));
  ASSERT_EQ(one_hand.exit_code, 0) << one_hand.stderr_text;
  const auto no_left = RunTool("evaluate", "joints --truth " + Path("sequence/joint_data.mat") + " --pred " +
                                               Path("two.jsonl") + " --pred-side left --report " + Path("left.json"));
  ASSERT_EQ(no_left.exit_code, 0) << no_left.stderr_text;
  EXPECT_EQ(nlohmann::json::parse(ReadFileText(Path("left.json"))).at("predictions")[0].at("missing_frames"), 4)
      << "the right hand's file has no left hand";
  const auto keypoints = RunTool("track", Models() + "--input " + Path("sequence") + " --hands 2 --keypoints " +
                                              Path("sequence/joint_data.mat") + " --out " + Path("x.jsonl"));
  EXPECT_NE(keypoints.exit_code, 0);
  EXPECT_NE(keypoints.stderr_text.find("--keypoints"), std::string::npos) << keypoints.stderr_text;
}

}  // namespace
}  // namespace handpose
