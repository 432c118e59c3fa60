#include "handpose/core/binary_file.h"

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

using testing::TempDir;

VersionedFile SampleFile() {
  BinaryWriter writer;
  writer.Write<std::int32_t>(-7);
  writer.Write<double>(3.25);
  const std::vector<float> weights = {1.5f, -2.0f, 1e-9f};
  writer.WriteArray<float>(weights);
  writer.WriteString("relu");
  return {"forest", 2, {{"trees", 4}, {"note", "sample"}}, writer.bytes()};
}

TEST(BinaryFile, RoundTripKeepsHeaderMetadataAndPayload) {
  TempDir dir;
  WriteVersionedFile(dir / "model.bin", SampleFile());
  const VersionedFile read = ReadVersionedFile(dir / "model.bin", "forest", 2);
  EXPECT_EQ(read.kind, "forest");
  EXPECT_EQ(read.version, 2);
  EXPECT_EQ(read.metadata["trees"], 4);
  BinaryReader reader(read.payload, "model.bin");
  EXPECT_EQ(reader.Read<std::int32_t>("a"), -7);
  EXPECT_EQ(reader.Read<double>("b"), 3.25);
  std::array<float, 3> weights{};
  reader.ReadArray<float>("weights", weights);
  EXPECT_EQ(weights[2], 1e-9f);
  EXPECT_EQ(reader.ReadString("activation"), "relu");
  reader.ExpectEnd();
}

TEST(BinaryFile, HeaderIsReadableText) {
  TempDir dir;
  WriteVersionedFile(dir / "model.bin", SampleFile());
  const std::string text = ReadFileText(dir / "model.bin");
  EXPECT_EQ(text.substr(0, text.find('\n')), "handpose forest 2");
}

TEST(BinaryFile, WrongKindNewerVersionAndForeignFilesAreRejected) {
  TempDir dir;
  WriteVersionedFile(dir / "model.bin", SampleFile());
  EXPECT_THROW(ReadVersionedFile(dir / "model.bin", "convnet", 5), Error);
  try {
    ReadVersionedFile(dir / "model.bin", "forest", 1);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("newer than this build reads"), std::string::npos) << e.what();
  }
  testing::WriteBytes(dir / "foreign.bin", "GIF89a....");
  EXPECT_THROW(ReadVersionedFile(dir / "foreign.bin", "forest", 2), Error);
}

TEST(BinaryFile, EveryTruncationAndAnyFlippedByteIsDetected) {
  TempDir dir;
  WriteVersionedFile(dir / "model.bin", SampleFile());
  const std::string bytes = ReadFileText(dir / "model.bin");
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    testing::WriteBytes(dir / "cut.bin", bytes.substr(0, cut));
    EXPECT_THROW(ReadVersionedFile(dir / "cut.bin", "forest", 2), Error) << "cut at " << cut;
  }
  const std::size_t payload_start = bytes.size() - 4 - SampleFile().payload.size();
  for (std::size_t i = payload_start; i < bytes.size(); ++i) {
    std::string damaged = bytes;
    damaged[i] = static_cast<char>(damaged[i] ^ 0x10);
    testing::WriteBytes(dir / "damaged.bin", damaged);
    EXPECT_THROW(ReadVersionedFile(dir / "damaged.bin", "forest", 2), Error) << "byte " << i;
  }
  testing::WriteBytes(dir / "long.bin", bytes + "x");
  EXPECT_THROW(ReadVersionedFile(dir / "long.bin", "forest", 2), Error);
}

TEST(BinaryReader, NamesTheFieldThatRanPastTheEnd) {
  BinaryWriter writer;
  writer.Write<std::uint16_t>(1);
  BinaryReader reader(writer.bytes(), "weights.bin");
  try {
    reader.Read<std::uint64_t>("layer count");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("weights.bin"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("layer count"), std::string::npos);
  }
}

TEST(BinaryReader, ArrayLengthsAreChecked) {
  BinaryWriter writer;
  const std::vector<double> values = {1, 2, 3};
  writer.WriteArray<double>(values);
  {
    std::array<double, 2> wrong{};
    BinaryReader reader(writer.bytes(), "x");
    EXPECT_THROW(reader.ReadArray<double>("values", wrong), Error);
  }
  {
    BinaryReader reader(writer.bytes(), "x");
    EXPECT_THROW(reader.ReadVector<std::vector<double>>("values", 2), Error);
  }
  {
    BinaryReader reader(writer.bytes(), "x");
    EXPECT_EQ(reader.ReadVector<std::vector<double>>("values", 3), values);
  }
}

}  // namespace
}  // namespace handpose
