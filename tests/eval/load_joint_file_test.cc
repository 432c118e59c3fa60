#include "handpose/eval/load_joint_file.h"

#include <gtest/gtest.h>

#include "handpose/core/error.h"
#include "handpose/core/joints_text.h"
#include "handpose/core/mat_file.h"
#include "handpose/core/nyu_joints.h"
#include "handpose/core/nyu_mat_files.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

using testing::TempDir;

JointFrames NyuFrames(int frames) {
  JointFrames result;
  for (int f = 0; f < frames; ++f) {
    JointFrame frame(kNyuJointCount, 3);
    for (int j = 0; j < kNyuJointCount; ++j) frame.row(j) << j, 10 * f, 700 + j;
    result.push_back(frame);
  }
  return result;
}

TEST(LoadJointFile, JointDataMatGivesTheFourteenJointsOfTheChosenCamera) {
  TempDir dir;
  NyuJointData data;
  JointFrames camera2 = NyuFrames(3);
  for (auto& frame : camera2) frame.col(0).array() += 1000;
  data.joint_uvd = {NyuFrames(3), camera2};
  data.joint_xyz = data.joint_uvd;
  WriteNyuJointData(dir / "joint_data.mat", data);

  const JointFile first = LoadJointFile(dir / "joint_data.mat");
  ASSERT_EQ(first.uvd.size(), 3u);
  ASSERT_EQ(first.uvd[0].rows(), kNyuEvaluationJointCount);
  EXPECT_TRUE(first.has_depth);
  for (int i = 0; i < kNyuEvaluationJointCount; ++i) {
    EXPECT_EQ(first.uvd[2](i, 0), NyuEvaluationJointIndices()[static_cast<std::size_t>(i)]);
  }
  EXPECT_EQ(LoadJointFile(dir / "joint_data.mat", 2).uvd[0](0, 0), 1000);
  EXPECT_THROW(LoadJointFile(dir / "joint_data.mat", 3), Error);
}

TEST(LoadJointFile, PredictionsMatIsUvOnly) {
  TempDir dir;
  WriteNyuPredictions(dir / "test_predictions.mat", {{}, NyuFrames(2)});
  const JointFile file = LoadJointFile(dir / "test_predictions.mat");
  EXPECT_FALSE(file.has_depth);
  EXPECT_EQ(file.uvd[1](13, 2), 0);
  EXPECT_EQ(file.uvd[1](13, 0), 32);
  EXPECT_EQ(file.name, "test_predictions");
}

TEST(LoadJointFile, UnknownMatContentIsAnError) {
  TempDir dir;
  WriteMatFile(dir / "other.mat", {{"weights", {{2, 2}, {1, 2, 3, 4}}, {}}});
  EXPECT_THROW(LoadJointFile(dir / "other.mat"), Error);
  WriteNyuPredictions(dir / "short.mat", {{}, JointFrames(2, JointFrame::Ones(20, 3))});
  EXPECT_THROW(LoadJointFile(dir / "short.mat"), Error) << "NYU .mat files hold 36 joints";
}

TEST(LoadJointFile, TextFilesHaveDepth) {
  TempDir dir;
  WriteJointsText(dir / "pred.txt", JointFrames(2, JointFrame::Constant(kNyuEvaluationJointCount, 3, 5)));
  const JointFile file = LoadJointFile(dir / "pred.txt");
  EXPECT_TRUE(file.has_depth);
  EXPECT_EQ(file.uvd.size(), 2u);
}

}  // namespace
}  // namespace handpose
