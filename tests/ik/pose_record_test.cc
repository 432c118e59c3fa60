#include "handpose/ik/pose_record.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "testing/error_of.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

using testing::ErrorOf;

PoseRecord Record(int frame) {
  PoseRecord record;
  record.frame = frame;
  for (int i = 0; i < kPoseCoefficientCount; ++i) record.coefficients[i] = 0.01 * i - 0.2 + frame;
  record.scale = 1.0312;
  for (int k = 0; k < kPoseRecordKeypointCount; ++k) {
    PoseRecordKeypoint keypoint;
    keypoint.name = "K" + std::to_string(k);
    keypoint.uvd = {300.125 + k, 200.5 - k, 650.25};
    keypoint.xyz = {-10.5 + k, 20.25, 650.25};
    keypoint.confidence = 0.1 * k;
    record.keypoints.push_back(keypoint);
  }
  record.objective = 3.25;
  record.residual_px = 0.75;
  record.residual_mm = frame == 2 ? std::numeric_limits<double>::quiet_NaN() : 1.5;
  record.timings_ms = {{"targets", 0.01}, {"swarm", 0.9}, {"lm", 0.4}};
  return record;
}

// The error of reading text as poses.jsonl; the test fails when reading succeeds.
std::string ReadError(const testing::TempDir& dir, const std::string& text) {
  testing::WriteBytes(dir / "poses.jsonl", text);
  try {
    ReadPoseRecords(dir / "poses.jsonl");
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for: " << text.substr(0, 80);
  return "";
}

TEST(PoseRecord, RoundTrip) {
  testing::TempDir dir;
  const std::vector<PoseRecord> records = {Record(1), Record(2), Record(5)};
  WritePoseRecords(dir / "poses.jsonl", records);
  const std::string text = ReadFileText(dir / "poses.jsonl");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
  const std::vector<PoseRecord> read = ReadPoseRecords(dir / "poses.jsonl");
  ASSERT_EQ(read.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(read[i].frame, records[i].frame);
    EXPECT_EQ(read[i].coefficients, records[i].coefficients);
    EXPECT_EQ(read[i].scale, records[i].scale);
    EXPECT_EQ(read[i].objective, records[i].objective);
    EXPECT_EQ(read[i].timings_ms, records[i].timings_ms);
    ASSERT_EQ(read[i].keypoints.size(), 14u);
    EXPECT_EQ(read[i].keypoints[13].name, "K13");
    EXPECT_EQ(read[i].keypoints[13].uvd, records[i].keypoints[13].uvd);
    EXPECT_EQ(read[i].keypoints[13].xyz, records[i].keypoints[13].xyz);
    EXPECT_DOUBLE_EQ(read[i].keypoints[13].confidence, 1.3);
  }
  EXPECT_TRUE(std::isnan(read[1].residual_mm));
  EXPECT_EQ(read[0].residual_mm, 1.5);
  // Indexed by frame number: frames 3 and 4 have no record and read as missing (NaN).
  const JointFrames uvd = PoseRecordsUvd(read);
  ASSERT_EQ(uvd.size(), 5u);
  EXPECT_EQ(uvd[0].rows(), 14);
  EXPECT_DOUBLE_EQ(uvd[0](2, 0), 302.125);
  EXPECT_TRUE(uvd[2].array().isNaN().all());
  EXPECT_EQ(uvd[4], PoseRecordUvd(read[2]));
  EXPECT_EQ(PoseRecordsUvd(read, 7).size(), 7u);
}

TEST(PoseRecord, TheThicknessIsWrittenWhereItIsNotZero) {
  testing::TempDir dir;
  PoseRecord thick = Record(2);
  thick.thickness_mm = 2.5;
  EXPECT_EQ(PoseRecordToJsonLine(Record(1)).find("thickness_offset_mm"), std::string::npos);
  WritePoseRecords(dir / "poses.jsonl", {Record(1), thick});
  const std::vector<PoseRecord> read = ReadPoseRecords(dir / "poses.jsonl");
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].thickness_mm, 0);
  EXPECT_EQ(read[1].thickness_mm, 2.5);
  thick.thickness_mm = 10;
  EXPECT_THROW(PoseRecordToJsonLine(thick), Error);
  std::string bad = PoseRecordToJsonLine(Record(1));
  bad.replace(bad.find("\"keypoints\""), 0, "\"thickness_offset_mm\":-12,");
  EXPECT_NE(ReadError(dir, bad + "\n").find("line 1: 'thickness_offset_mm' must lie in (-10, 10)"), std::string::npos);
  bad = PoseRecordToJsonLine(Record(1));
  bad.replace(bad.find("\"keypoints\""), 0, "\"thickness_offset_mm\":\"thick\",");
  EXPECT_NE(ReadError(dir, bad + "\n").find("line 1: 'thickness_offset_mm'"), std::string::npos);
}

TEST(PoseRecord, TheSideIsWrittenAndReadAsRightWhereItIsMissing) {
  testing::TempDir dir;
  PoseRecord left = Record(2);
  left.side = HandSide::kLeft;
  EXPECT_NE(PoseRecordToJsonLine(Record(1)).find("\"side\":\"right\""), std::string::npos);
  std::string old = PoseRecordToJsonLine(Record(3));
  old.erase(old.find("\"side\":\"right\","), std::string("\"side\":\"right\",").size());
  WriteFileAtomically(dir / "poses.jsonl",
                      PoseRecordToJsonLine(Record(1)) + "\n" + PoseRecordToJsonLine(left) + "\n" + old + "\n");
  const std::vector<PoseRecord> read = ReadPoseRecords(dir / "poses.jsonl");
  ASSERT_EQ(read.size(), 3u);
  EXPECT_EQ(read[0].side, HandSide::kRight);
  EXPECT_EQ(read[1].side, HandSide::kLeft);
  EXPECT_EQ(read[2].side, HandSide::kRight) << "files written before sides were are right hands";
  for (const char* side : {"\"Left\"", "3", "null"}) {
    std::string bad = PoseRecordToJsonLine(Record(1));
    bad.replace(bad.find("\"right\""), std::string("\"right\"").size(), side);
    EXPECT_NE(ReadError(dir, bad + "\n").find("line 1: 'side' must be \"right\" or \"left\""), std::string::npos)
        << side;
  }
}

TEST(PoseRecord, AFrameOfSeveralHandsHasALinePerHandInIncreasingId) {
  testing::TempDir dir;
  const auto hand = [](int frame, int id, HandSide side) {
    PoseRecord record = Record(frame);
    record.hand = id;
    record.side = side;
    return record;
  };
  const std::vector<PoseRecord> records = {hand(1, 1, HandSide::kRight), hand(2, 1, HandSide::kRight),
                                           hand(2, 2, HandSide::kLeft), MissingPoseRecord(3, "no hand"),
                                           hand(4, 2, HandSide::kLeft)};
  WritePoseRecords(dir / "poses.jsonl", records);
  const std::vector<PoseRecord> read = ReadPoseRecords(dir / "poses.jsonl");
  ASSERT_EQ(read.size(), 5u);
  EXPECT_EQ(read[2].hand, 2);
  EXPECT_EQ(read[2].side, HandSide::kLeft);
  // The evaluation takes one hand: by id or by side; a frame without it has no pose.
  EXPECT_NE(ErrorOf([&] { PoseRecordsUvd(read); }).find("frame 2 has several hands"), std::string::npos);
  const std::vector<PoseRecord> left = SelectPoseRecords(read, std::nullopt, HandSide::kLeft);
  ASSERT_EQ(left.size(), 4u);
  EXPECT_FALSE(left[0].has_pose) << "frame 1 holds only the right hand";
  EXPECT_EQ(left[1].frame, 2);
  EXPECT_EQ(left[1].hand, 2);
  EXPECT_FALSE(left[2].has_pose);
  EXPECT_EQ(left[3].frame, 4);
  const JointFrames uvd = PoseRecordsUvd(left);
  ASSERT_EQ(uvd.size(), 4u);
  EXPECT_TRUE(uvd[0].array().isNaN().all());
  EXPECT_FALSE(uvd[1].array().isNaN().any());
  EXPECT_EQ(SelectPoseRecords(read, 1, std::nullopt).size(), 4u);
  EXPECT_EQ(SelectPoseRecords(read, 1, HandSide::kLeft)[1].has_pose, false);
  // Out of order: a hand id that does not rise, a hand line after a frame without a pose.
  const std::string one = PoseRecordToJsonLine(hand(2, 1, HandSide::kRight));
  const std::string two = PoseRecordToJsonLine(hand(2, 2, HandSide::kLeft));
  EXPECT_NE(ReadError(dir, two + "\n" + one + "\n").find("line 2: frame 2, hand 1 does not follow hand 2"), std::string::npos);
  EXPECT_NE(ReadError(dir, PoseRecordToJsonLine(MissingPoseRecord(2, "none")) + "\n" + one + "\n").find("line 2: frame 2"),
            std::string::npos);
  std::string bad = one;
  bad.replace(bad.find("\"hand\":1"), 8, "\"hand\":0");
  EXPECT_NE(ReadError(dir, bad + "\n").find("line 1: 'hand' must be an integer from 1 to 1000000"), std::string::npos);
}

TEST(PoseRecord, AFrameWithoutAPoseIsALineOfItsOwn) {
  testing::TempDir dir;
  const std::vector<PoseRecord> records = {Record(1), MissingPoseRecord(2, "no hand: nothing found"), Record(3)};
  WritePoseRecords(dir / "poses.jsonl", records);
  const std::vector<PoseRecord> read = ReadPoseRecords(dir / "poses.jsonl");
  ASSERT_EQ(read.size(), 3u);
  EXPECT_TRUE(read[0].has_pose);
  EXPECT_FALSE(read[1].has_pose);
  EXPECT_EQ(read[1].frame, 2);
  EXPECT_EQ(read[1].note, "no hand: nothing found");
  EXPECT_TRUE(read[1].keypoints.empty());
  EXPECT_TRUE(PoseRecordUvd(read[1]).array().isNaN().all());
  EXPECT_TRUE(read[2].has_pose);
  EXPECT_NE(ReadError(dir, "{\"frame\": 1, \"has_pose\": 0}\n").find("has_pose"), std::string::npos);
}

TEST(PoseRecord, BadFilesGiveOneLineErrorsNamingFileAndLine) {
  testing::TempDir dir;
  const std::string good = PoseRecordToJsonLine(Record(1)) + "\n";
  const std::string second = PoseRecordToJsonLine(Record(2));
  struct Case {
    std::string text;
    std::string expected;
  };
  std::string nan_line = second;
  nan_line.replace(nan_line.find("\"scale\":1.0312"), 14, "\"scale\":NaN");
  std::string absurd = second;
  absurd.replace(absurd.find("[1.8,"), 5, "[1e300,");
  std::string short_coefficients = second;
  short_coefficients.replace(short_coefficients.find("[1.8,"), 5, "[");
  std::string overflow = second;
  overflow.replace(overflow.find("[1.8,"), 5, "[1.8e650,");
  std::string far_frame = second;
  far_frame.replace(far_frame.find("\"frame\":2"), 9, "\"frame\":20000000000");
  std::string missing = second;
  missing.replace(missing.find("\"objective\""), 11, "\"objectiv\"");
  std::string thirteen = PoseRecordToJsonLine(Record(2));
  const std::size_t last = thirteen.rfind(",{\"name\"");
  thirteen.erase(last, thirteen.find('}', last) - last + 1);
  const std::vector<Case> cases = {
      {good + second.substr(0, second.size() / 2) + "\n", "line 2: not a complete JSON object"},
      {good + nan_line + "\n", "line 2: not a complete JSON object"},
      {good + short_coefficients + "\n", "line 2: 'coefficients' must be an array of 42 numbers"},
      {good + absurd + "\n", "line 2: 'coefficients' holds"},
      {good + overflow + "\n", "line 2: not valid JSON: number overflow"},
      {good + far_frame + "\n", "line 2: 'frame' must be an integer from 1 to 1000000000"},
      {good + missing + "\n", "line 2: missing field 'objective'"},
      {good + thirteen + "\n", "line 2: 'keypoints' must hold 14 keypoints"},
      {good + good, "line 2: frame 1, hand 1 does not follow hand 1"},
      {"\n", "holds no pose records"},
  };
  for (const Case& c : cases) {
    const std::string message = ReadError(dir, c.text);
    EXPECT_NE(message.find("poses.jsonl: "), std::string::npos) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  try {
    ReadPoseRecords(dir / "missing.jsonl");
    ADD_FAILURE() << "no error for a missing file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.jsonl: no such file"), std::string::npos) << e.what();
  }
}

TEST(PoseRecord, WritingNonFiniteValuesIsAnError) {
  testing::TempDir dir;
  PoseRecord record = Record(1);
  record.keypoints[3].xyz.x() = NAN;
  EXPECT_THROW(WritePoseRecords(dir / "poses.jsonl", {record}), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "poses.jsonl"));
  record = Record(1);
  record.keypoints.pop_back();
  EXPECT_THROW(PoseRecordToJsonLine(record), Error);
}

}  // namespace
}  // namespace handpose
