#include "handpose/convnet/convnet_model_file.h"

#include <cmath>

#include "handpose/convnet/int8_rows.h"
#include "handpose/core/binary_file.h"
#include "handpose/core/error.h"
#include "handpose/core/json_error_text.h"

namespace handpose {
namespace {

// The fully connected layers' weight tensors are the ones stored as int8 in version 2.
bool IsFullyConnectedWeights(const ParameterInfo& info) {
  return info.name.rfind("fc", 0) == 0 && !info.is_bias;
}

}  // namespace

void WriteConvNetFile(const std::filesystem::path& path, const ConvNetModel& model, WeightPrecision fc_storage) {
  const std::vector<ParameterInfo> infos = DescribeParameters(model.architecture);
  model.preprocessing.Check();
  CheckInput(fc_storage != WeightPrecision::kBfloat16, path.string(),
             "the fully connected weights are stored as fp32 or int8, not bf16");
  const bool int8 = fc_storage == WeightPrecision::kInt8;
  CheckInput(model.parameters.tensors.size() == infos.size(), path.string(),
             "the parameters do not match the architecture");
  nlohmann::json tensors = nlohmann::json::array();
  BinaryWriter writer;
  std::size_t bytes = 0;
  for (const std::vector<float>& tensor : model.parameters.tensors) bytes += sizeof(std::uint64_t) + tensor.size() * sizeof(float);
  writer.Reserve(int8 ? bytes / 3 : bytes);
  for (std::size_t t = 0; t < infos.size(); ++t) {
    const std::vector<float>& tensor = model.parameters.tensors[t];
    CheckInput(static_cast<std::int64_t>(tensor.size()) == infos[t].size, path.string(),
               infos[t].name + " has the wrong size");
    const bool quantize = int8 && IsFullyConnectedWeights(infos[t]);
    tensors.push_back({{"name", infos[t].name}, {"size", infos[t].size}, {"storage", quantize ? "int8" : "fp32"}});
    if (quantize) {
      // Rows are the layer's outputs; fan_in is its inputs.
      const Int8Rows rows = QuantizeRowsToInt8(infos[t].size / infos[t].fan_in, infos[t].fan_in, tensor);
      writer.WriteArray<std::int8_t>(rows.values);
      writer.WriteArray<float>(rows.scales);
    } else {
      writer.WriteArray<float>(tensor);
    }
  }
  VersionedFile file;
  file.kind = "convnet";
  file.version = int8 ? 2 : 1;
  file.metadata = {{"architecture", model.architecture.ToJson()},
                   {"preprocessing", model.preprocessing.ToJson()},
                   {"training", model.training},
                   {"tensors", tensors}};
  if (int8) file.metadata["fc_weights"] = "int8";
  file.payload = writer.TakeBytes();
  WriteVersionedFile(path, file);
}

ConvNetModel ReadConvNetFile(const std::filesystem::path& path) {
  const VersionedFile file = ReadVersionedFile(path, "convnet", kConvNetFileVersion);
  ConvNetModel model;
  try {
    model.architecture = NetworkArchitecture::FromJson(file.metadata.at("architecture"));
    model.preprocessing = PreprocessOptions::FromJson(file.metadata.at("preprocessing"));
    model.training = file.metadata.value("training", nlohmann::json::object());
    if (file.version >= 2) {
      const std::string fc_weights = file.metadata.at("fc_weights").get<std::string>();
      CheckInput(fc_weights == "int8", "fc_weights", "is '" + fc_weights + "', not int8");
      model.stored_fc_precision = WeightPrecision::kInt8;
    }
  } catch (const Error& e) {
    ThrowFileError(path, e.what());
  } catch (const nlohmann::json::exception& e) {
    ThrowFileError(path, std::string("metadata: ") + JsonErrorText(e));
  }
  model.parameters = ZeroParameters<float>(model.architecture);
  const std::vector<ParameterInfo> infos = DescribeParameters(model.architecture);
  BinaryReader reader(file.payload, path.string());
  std::vector<std::int8_t> values;
  std::vector<float> scales;
  for (std::size_t t = 0; t < infos.size(); ++t) {
    std::vector<float>& tensor = model.parameters.tensors[t];
    if (model.stored_fc_precision != WeightPrecision::kInt8 || !IsFullyConnectedWeights(infos[t])) {
      reader.ReadArray<float>(infos[t].name, tensor);
      continue;
    }
    const std::int64_t cols = infos[t].fan_in, rows = infos[t].size / cols;
    values.resize(tensor.size());
    scales.resize(static_cast<std::size_t>(rows));
    reader.ReadArray<std::int8_t>(infos[t].name, values);
    reader.ReadArray<float>(infos[t].name + " scales", scales);
    for (std::int64_t r = 0; r < rows; ++r) {
      const float scale = scales[static_cast<std::size_t>(r)];
      if (!std::isfinite(scale) || scale < 0) {
        ThrowFileError(path, infos[t].name + ": row " + std::to_string(r) + " has a scale that is not finite and >= 0");
      }
      for (std::int64_t c = 0; c < cols; ++c) {
        const std::size_t i = static_cast<std::size_t>(r * cols + c);
        tensor[i] = scale * values[i];
      }
    }
  }
  reader.ExpectEnd();
  return model;
}

}  // namespace handpose
