#include "handpose/model/pose_file.h"

#include <gtest/gtest.h>

#include "handpose/core/error.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

TEST(PoseFile, RoundTripIsExactEnough) {
  testing::TempDir dir;
  std::vector<PoseCoefficients> poses(3);
  for (int p = 0; p < 3; ++p) {
    for (int i = 0; i < kPoseCoefficientCount; ++i) poses[static_cast<std::size_t>(p)][i] = 0.001 * i * (p + 1) - 0.3;
  }
  WritePoseFile(dir / "poses.txt", poses);
  const std::vector<PoseCoefficients> read = ReadPoseFile(dir / "poses.txt");
  ASSERT_EQ(read.size(), 3u);
  for (std::size_t p = 0; p < 3; ++p) EXPECT_LT((read[p] - poses[p]).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(PoseFile, BadLinesAreErrorsWithTheirNumbers) {
  testing::TempDir dir;
  std::string good;
  for (int i = 0; i < kPoseCoefficientCount; ++i) good += "0 ";
  testing::WriteBytes(dir / "a.txt", "# comment\n" + good + "\n0 1 2\n");
  try {
    ReadPoseFile(dir / "a.txt");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3 has 3 numbers, expected 42"), std::string::npos) << e.what();
  }
  testing::WriteBytes(dir / "nan.txt", "nan " + good.substr(2) + "\n");
  EXPECT_THROW(ReadPoseFile(dir / "nan.txt"), Error);
  testing::WriteBytes(dir / "far.txt", "1e308 " + good.substr(2) + "\n");
  try {
    ReadPoseFile(dir / "far.txt");
    FAIL() << "no error for a start pose at 1e308";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("far.txt: line 1: '1e308' is beyond"), std::string::npos) << e.what();
  }
  testing::WriteBytes(dir / "empty.txt", "# nothing\n");
  EXPECT_THROW(ReadPoseFile(dir / "empty.txt"), Error);
  std::vector<PoseCoefficients> bad(1, PoseCoefficients::Zero());
  bad[0][7] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(WritePoseFile(dir / "bad.txt", bad), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.txt"));
}

}  // namespace
}  // namespace handpose
