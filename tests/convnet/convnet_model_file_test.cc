#include "handpose/convnet/convnet_model_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "handpose/convnet/inference_engine.h"
#include "handpose/convnet/int8_rows.h"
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

// The bank inputs of arch, filled with a fixed ramp.
std::vector<std::vector<float>> RampInputs(const NetworkArchitecture& arch) {
  std::vector<std::vector<float>> inputs;
  for (const BankArchitecture& bank : arch.banks) {
    std::vector<float>& input = inputs.emplace_back(static_cast<std::size_t>(bank.input_size) * bank.input_size);
    for (std::size_t i = 0; i < input.size(); ++i) input[i] = std::sin(0.37f * static_cast<float>(i));
  }
  return inputs;
}

std::vector<float> RunNetwork(const ConvNetModel& model, WeightPrecision precision) {
  InferenceOptions options;
  options.fc_precision = precision;
  InferenceEngine engine(model.architecture, model.parameters, options);
  const std::vector<std::vector<float>> inputs = RampInputs(model.architecture);
  std::vector<const float*> pointers;
  for (const std::vector<float>& input : inputs) pointers.push_back(input.data());
  const std::span<const float> out = engine.Run(pointers);
  return {out.begin(), out.end()};
}

TEST(ConvNetModelFile, Int8StorageKeepsWhatInt8InferenceUses) {
  testing::TempDir dir;
  const ConvNetModel model = SmallModel();
  WriteConvNetFile(dir / "net.bin", model);
  WriteConvNetFile(dir / "int8.bin", model, WeightPrecision::kInt8);
  EXPECT_EQ(ReadFileText(dir / "int8.bin").substr(0, 19), "handpose convnet 2\n");
  const ConvNetModel read = ReadConvNetFile(dir / "int8.bin");
  EXPECT_EQ(read.stored_fc_precision, WeightPrecision::kInt8);
  EXPECT_EQ(ReadConvNetFile(dir / "net.bin").stored_fc_precision, WeightPrecision::kFloat32);
  EXPECT_EQ(read.architecture.ToJson(), model.architecture.ToJson());
  EXPECT_EQ(read.training, model.training);
  const std::vector<ParameterInfo> infos = DescribeParameters(model.architecture);
  int quantized = 0;
  for (std::size_t t = 0; t < infos.size(); ++t) {
    const std::vector<float>& original = model.parameters.tensors[t];
    const std::vector<float>& stored = read.parameters.tensors[t];
    if (infos[t].name.rfind("fc", 0) != 0 || infos[t].is_bias) {
      EXPECT_EQ(stored, original) << infos[t].name << " is stored exactly";
      continue;
    }
    ++quantized;
    // Each weight within half a step of its row's scale, and exactly the int8 rows' dequantized value.
    const std::int64_t cols = infos[t].fan_in, rows = infos[t].size / cols;
    const Int8Rows expected = QuantizeRowsToInt8(rows, cols, original);
    for (std::int64_t r = 0; r < rows; ++r) {
      for (std::int64_t c = 0; c < cols; ++c) {
        const std::size_t i = static_cast<std::size_t>(r * cols + c);
        ASSERT_EQ(stored[i], expected.Dequantized(r, c)) << infos[t].name << " " << r << "," << c;
        ASSERT_LE(std::abs(stored[i] - original[i]), 0.5f * expected.scales[static_cast<std::size_t>(r)] * 1.0001f);
      }
    }
  }
  EXPECT_EQ(quantized, static_cast<int>(model.architecture.fc_sizes.size()));
  // The file is smaller, and int8 inference on it gives what int8 inference on the fp32 file gives.
  EXPECT_LT(std::filesystem::file_size(dir / "int8.bin"), std::filesystem::file_size(dir / "net.bin"));
  const std::vector<float> from_fp32 = RunNetwork(model, WeightPrecision::kInt8);
  const std::vector<float> from_int8 = RunNetwork(read, WeightPrecision::kInt8);
  ASSERT_EQ(from_fp32.size(), from_int8.size());
  for (std::size_t i = 0; i < from_fp32.size(); ++i) EXPECT_NEAR(from_int8[i], from_fp32[i], 1e-6f) << i;
  // bf16 is an inference precision, not a storage.
  EXPECT_THROW(WriteConvNetFile(dir / "bf16.bin", model, WeightPrecision::kBfloat16), Error);
}

TEST(ConvNetModelFile, DamagedInt8FilesAreClearErrors) {
  testing::TempDir dir;
  WriteConvNetFile(dir / "int8.bin", SmallModel(), WeightPrecision::kInt8);
  const VersionedFile file = ReadVersionedFile(dir / "int8.bin", "convnet", kConvNetFileVersion);
  // Another storage named, or none.
  VersionedFile other = file;
  other.metadata["fc_weights"] = "int4";
  WriteVersionedFile(dir / "int4.bin", other);
  ExpectErrorMentioning(dir / "int4.bin", "int4");
  other.metadata.erase("fc_weights");
  WriteVersionedFile(dir / "unnamed.bin", other);
  ExpectErrorMentioning(dir / "unnamed.bin", "fc_weights");
  // A payload cut short inside the int8 weights names the tensor.
  VersionedFile cut = file;
  cut.payload.resize(cut.payload.size() / 2);
  WriteVersionedFile(dir / "cut.bin", cut);
  ExpectErrorMentioning(dir / "cut.bin", "fc");
  // A scale that is not finite.
  VersionedFile nan = file;
  const std::vector<ParameterInfo> infos = DescribeParameters(SmallModel().architecture);
  std::size_t offset = 0;
  for (const ParameterInfo& info : infos) {
    if (info.name == "fc0.weights") {
      offset += sizeof(std::uint64_t) + static_cast<std::size_t>(info.size) + sizeof(std::uint64_t);
      break;
    }
    offset += sizeof(std::uint64_t) + static_cast<std::size_t>(info.size) * sizeof(float);
  }
  const float bad = std::nanf("");
  std::memcpy(nan.payload.data() + offset, &bad, sizeof(bad));
  WriteVersionedFile(dir / "nan.bin", nan);
  ExpectErrorMentioning(dir / "nan.bin", "scale");
}

}  // namespace
}  // namespace handpose
