#include "handpose/convnet/convnet_model_file.h"

#include <gtest/gtest.h>

#include "handpose/core/binary_file.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

ConvNetModel SmallModel() {
  ConvNetModel model;
  model.architecture = SmallArchitecture();
  model.preprocessing.input_size = 16;
  model.preprocessing.crop_side_mm = 250;
  model.parameters = InitializeParameters<float>(model.architecture, 5);
  model.training = {{"seed", 5}, {"epochs", 2}};
  return model;
}

void ExpectErrorMentioning(const std::filesystem::path& path, const std::string& what) {
  try {
    ReadConvNetFile(path);
    FAIL() << "expected an error reading " << path;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.filename().string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(ConvNetModelFile, RoundTripKeepsEverything) {
  testing::TempDir dir;
  const ConvNetModel model = SmallModel();
  WriteConvNetFile(dir / "net.bin", model);
  const ConvNetModel read = ReadConvNetFile(dir / "net.bin");
  EXPECT_EQ(read.architecture.ToJson(), model.architecture.ToJson());
  EXPECT_EQ(read.preprocessing.ToJson(), model.preprocessing.ToJson());
  EXPECT_EQ(read.training, model.training);
  EXPECT_EQ(read.parameters.tensors, model.parameters.tensors);
  // The first line says what the file is.
  EXPECT_EQ(ReadFileText(dir / "net.bin").substr(0, 19), "handpose convnet 1\n");
}

TEST(ConvNetModelFile, DamagedFilesAreClearErrors) {
  testing::TempDir dir;
  WriteConvNetFile(dir / "net.bin", SmallModel());
  const std::string bytes = ReadFileText(dir / "net.bin");
  testing::WriteTruncatedCopy(dir / "net.bin", dir / "truncated.bin", bytes.size() - 100);
  EXPECT_THROW(ReadConvNetFile(dir / "truncated.bin"), Error);
  // Another kind, a newer version.
  VersionedFile other{"forest", 1, nlohmann::json::object(), ""};
  WriteVersionedFile(dir / "forest.bin", other);
  ExpectErrorMentioning(dir / "forest.bin", "forest");
  VersionedFile newer{"convnet", kConvNetFileVersion + 1, nlohmann::json::object(), ""};
  WriteVersionedFile(dir / "newer.bin", newer);
  EXPECT_THROW(ReadConvNetFile(dir / "newer.bin"), Error);
  // Metadata that does not fit the payload: a bigger architecture than the tensors stored.
  VersionedFile mismatched = ReadVersionedFile(dir / "net.bin", "convnet", kConvNetFileVersion);
  mismatched.metadata["architecture"]["fc"] = {21, 48};
  WriteVersionedFile(dir / "mismatched.bin", mismatched);
  ExpectErrorMentioning(dir / "mismatched.bin", "fc0.weights");
  // A broken architecture.
  mismatched.metadata["architecture"]["fc"] = {20, 47};
  WriteVersionedFile(dir / "broken.bin", mismatched);
  ExpectErrorMentioning(dir / "broken.bin", "48");
  EXPECT_THROW(ReadConvNetFile(dir / "missing.bin"), Error);
}

}  // namespace
}  // namespace handpose
