#include "handpose/core/joints_text.h"

#include <gtest/gtest.h>

#include "handpose/core/error.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

using testing::TempDir;

JointFrames SampleFrames(int frames, int joints) {
  JointFrames result;
  for (int f = 0; f < frames; ++f) {
    JointFrame frame(joints, 3);
    for (int j = 0; j < joints; ++j) frame.row(j) << 100.125 + f + j, 200.5 - j, 700.25 + 3 * j;
    result.push_back(frame);
  }
  return result;
}

TEST(JointsText, RoundTripAtThreeDecimals) {
  TempDir dir;
  const JointFrames frames = SampleFrames(5, 14);
  WriteJointsText(dir / "pred.txt", frames);
  const JointFrames read = ReadJointsText(dir / "pred.txt");
  ASSERT_EQ(read.size(), frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) EXPECT_LT((read[f] - frames[f]).cwiseAbs().maxCoeff(), 5e-4);
}

TEST(JointsText, ReadsThePublishedGroundTruth) {
  const auto path = testing::SharedDataFile("nyu/nyu_test_groundtruth_label_0001-2000.txt");
  if (!path) GTEST_SKIP() << testing::MissingSharedData("nyu/nyu_test_groundtruth_label_0001-2000.txt");
  const JointFrames frames = ReadJointsText(*path);
  ASSERT_EQ(frames.size(), 2000u);
  EXPECT_DOUBLE_EQ(frames[0](0, 0), 169.221);
  EXPECT_DOUBLE_EQ(frames[0](13, 2), 778.299);
}

TEST(JointsText, BadLinesNameTheFileAndLine) {
  TempDir dir;
  const auto expect_error = [&](const std::string& text, const std::string& fragment) {
    testing::WriteBytes(dir / "labels.txt", text);
    try {
      ReadJointsText(dir / "labels.txt", 2);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("labels.txt"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error("1 2 3 4 5 6\n1 2 3 4 5\n", "line 2 has 5 numbers, expected 6");
  expect_error("1 2 3 4 5 nan\n", "line 1: 'nan' is not a finite number");
  expect_error("1 2 3 4 5 6x\n", "'6x'");
  expect_error("1 2 3 4 5 1e300\n", "line 1: '1e300' is beyond any keypoint's coordinate");
  expect_error("", "no frames");
  expect_error("\n  \n", "no frames");
}

}  // namespace
}  // namespace handpose
