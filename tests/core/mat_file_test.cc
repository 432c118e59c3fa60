#include "handpose/core/mat_file.h"

#include <gtest/gtest.h>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/nyu_joints.h"
#include "handpose/core/nyu_mat_files.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

using testing::TempDir;

NyuJointData SampleJointData(int cameras, int frames) {
  NyuJointData data;
  data.joint_names = NyuJointNames();
  for (int c = 0; c < cameras; ++c) {
    JointFrames uvd, xyz;
    for (int f = 0; f < frames; ++f) {
      JointFrame a(kNyuJointCount, 3), b(kNyuJointCount, 3);
      for (int j = 0; j < kNyuJointCount; ++j) {
        a.row(j) << 100 * c + f + 0.5 * j, 200 + j, 700 + f;
        b.row(j) << -c - 0.25 * j, f + 1.0, 710.0 + j;
      }
      uvd.push_back(a);
      xyz.push_back(b);
    }
    data.joint_uvd.push_back(uvd);
    data.joint_xyz.push_back(xyz);
  }
  return data;
}

TEST(MatFile, ArraysAndStringsRoundTripColumnMajor) {
  TempDir dir;
  MatArray array{{2, 3, 4}, {}};
  for (std::size_t i = 0; i < array.Count(); ++i) array.data.push_back(0.5 * static_cast<double>(i));
  WriteMatFile(dir / "v.mat", {{"values", array, {}}, {"names", {}, {"PALM_1", "TH_KNU3_A"}}});
  const MatArray read = ReadMatArray(dir / "v.mat", "values");
  EXPECT_EQ(read.dims, array.dims);
  EXPECT_EQ(read.data, array.data);
  EXPECT_EQ(read.data[read.Index({1, 2, 3})], 0.5 * (1 + 2 * 2 + 2 * 3 * 3));
  EXPECT_EQ(ReadMatStrings(dir / "v.mat", "names"), (std::vector<std::string>{"PALM_1", "TH_KNU3_A"}));
  const std::vector<std::string> variables = ListMatVariables(dir / "v.mat");
  EXPECT_EQ(variables, (std::vector<std::string>{"values", "names"}));
}

TEST(MatFile, NyuJointDataRoundTrip) {
  TempDir dir;
  const NyuJointData data = SampleJointData(3, 4);
  WriteNyuJointData(dir / "joint_data.mat", data);
  const NyuJointData read = ReadNyuJointData(dir / "joint_data.mat");
  EXPECT_EQ(read.joint_names, data.joint_names);
  ASSERT_EQ(read.joint_uvd.size(), 3u);
  ASSERT_EQ(read.joint_uvd[2].size(), 4u);
  for (int c = 0; c < 3; ++c) {
    for (int f = 0; f < 4; ++f) {
      EXPECT_EQ(read.joint_uvd[c][f], data.joint_uvd[c][f]);
      EXPECT_EQ(read.joint_xyz[c][f], data.joint_xyz[c][f]);
    }
  }
}

TEST(MatFile, ReadsThePapersPredictions) {
  const auto path = testing::SharedDataFile("nyu/test_predictions.mat");
  if (!path) GTEST_SKIP() << testing::MissingSharedData("nyu/test_predictions.mat");
  const NyuPredictions predictions = ReadNyuPredictions(*path);
  ASSERT_EQ(predictions.uvconf.size(), 8252u);
  ASSERT_EQ(predictions.uvconf[0].rows(), kNyuJointCount);
  // Non-zero only at the 14 evaluation joints.
  EXPECT_GT(predictions.uvconf[0](NyuEvaluationJointIndices()[0], 0), 0);
  EXPECT_EQ(predictions.uvconf[0].row(1).norm(), 0);
  EXPECT_EQ(predictions.joint_names.size(), static_cast<std::size_t>(kNyuEvaluationJointCount));
}

TEST(MatFile, TruncatedDamagedAndForeignFilesAreErrors) {
  TempDir dir;
  WriteNyuJointData(dir / "joint_data.mat", SampleJointData(1, 50));
  const std::size_t size = ReadFileBytes(dir / "joint_data.mat").size();
  for (std::size_t cut : {std::size_t{0}, std::size_t{100}, std::size_t{200}, size / 2, size - 8, size - 1}) {
    testing::WriteTruncatedCopy(dir / "joint_data.mat", dir / "cut.mat", cut);
    EXPECT_THROW(ReadNyuJointData(dir / "cut.mat"), Error) << "cut at " << cut << " of " << size;
  }
  testing::WriteBytes(dir / "text.mat", std::string(400, 'x'));
  EXPECT_THROW(ReadMatArray(dir / "text.mat", "joint_uvd"), Error);
  EXPECT_THROW(ReadMatArray(dir / "missing.mat", "joint_uvd"), Error);
  try {
    ReadMatArray(dir / "joint_data.mat", "pred_joint_uvconf");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no variable 'pred_joint_uvconf'"), std::string::npos) << e.what();
  }
}

// A file whose header is not level 5's is refused before matio sees it: matio reads a v4 file's counts
// unchecked (a 200-byte file made it allocate 1 GB).
TEST(MatFile, FilesOtherThanLevel5AreRefused) {
  TempDir dir;
  WriteNyuJointData(dir / "joint_data.mat", SampleJointData(1, 5));
  std::vector<std::uint8_t> bytes = ReadFileBytes(dir / "joint_data.mat");
  bytes[126] = 'M';  // big-endian marker
  bytes[127] = 'I';
  WriteFileAtomically(dir / "big_endian.mat", bytes);
  bytes = ReadFileBytes(dir / "joint_data.mat");
  bytes[125] = 2;  // the version of v7.3's (HDF5) header
  WriteFileAtomically(dir / "v73.mat", bytes);
  for (const char* name : {"big_endian.mat", "v73.mat"}) {
    try {
      ReadNyuJointData(dir / name);
      FAIL() << name << ": no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(name) + ": not a level-5 MATLAB .mat file"), std::string::npos) << e.what();
    }
  }
}

// matio does not check the zlib stream's checksum: a flipped byte inside the compressed data would be
// read as numbers.
TEST(MatFile, DamagedCompressedDataIsAnError) {
  TempDir dir;
  WriteNyuJointData(dir / "joint_data.mat", SampleJointData(1, 50));
  const std::vector<std::uint8_t> bytes = ReadFileBytes(dir / "joint_data.mat");
  for (std::size_t at : {std::size_t{128 + 8 + 40}, bytes.size() / 2, bytes.size() - 6}) {
    std::vector<std::uint8_t> damaged = bytes;
    damaged[at] ^= 0x5a;
    WriteFileAtomically(dir / "damaged.mat", damaged);
    try {
      ReadNyuJointData(dir / "damaged.mat");
      FAIL() << "a byte flipped at " << at << " of " << bytes.size() << " was not found";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("damaged.mat"), std::string::npos) << e.what();
    }
  }
}

TEST(MatFile, WrongShapesAndNonFiniteValuesAreErrors) {
  TempDir dir;
  WriteMatFile(dir / "flat.mat", {{"joint_uvd", {{10, 3}, std::vector<double>(30, 1.0)}, {}},
                                  {"joint_xyz", {{10, 3}, std::vector<double>(30, 1.0)}, {}}});
  EXPECT_THROW(ReadNyuJointData(dir / "flat.mat"), Error);
  MatArray with_nan{{1, 1, 2, 3}, std::vector<double>(6, 1.0)};
  with_nan.data[4] = std::nan("");
  WriteMatFile(dir / "nan.mat", {{"pred_joint_uvconf", with_nan, {}}});
  try {
    ReadNyuPredictions(dir / "nan.mat");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace handpose
