#include "handpose/convnet/convnet_model_file.h"

#include "handpose/core/binary_file.h"
#include "handpose/core/error.h"

namespace handpose {

void WriteConvNetFile(const std::filesystem::path& path, const ConvNetModel& model) {
  const std::vector<ParameterInfo> infos = DescribeParameters(model.architecture);
  model.preprocessing.Check();
  CheckInput(model.parameters.tensors.size() == infos.size(), path.string(),
             "the parameters do not match the architecture");
  nlohmann::json tensors = nlohmann::json::array();
  BinaryWriter writer;
  std::size_t bytes = 0;
  for (const std::vector<float>& tensor : model.parameters.tensors) bytes += sizeof(std::uint64_t) + tensor.size() * sizeof(float);
  writer.Reserve(bytes);
  for (std::size_t t = 0; t < infos.size(); ++t) {
    CheckInput(static_cast<std::int64_t>(model.parameters.tensors[t].size()) == infos[t].size, path.string(),
               infos[t].name + " has the wrong size");
    tensors.push_back({{"name", infos[t].name}, {"size", infos[t].size}});
    writer.WriteArray<float>(model.parameters.tensors[t]);
  }
  VersionedFile file;
  file.kind = "convnet";
  file.version = kConvNetFileVersion;
  file.metadata = {{"architecture", model.architecture.ToJson()},
                   {"preprocessing", model.preprocessing.ToJson()},
                   {"training", model.training},
                   {"tensors", tensors}};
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
  } catch (const Error& e) {
    ThrowFileError(path, e.what());
  } catch (const nlohmann::json::exception& e) {
    ThrowFileError(path, std::string("metadata: ") + e.what());
  }
  model.parameters = ZeroParameters<float>(model.architecture);
  const std::vector<ParameterInfo> infos = DescribeParameters(model.architecture);
  BinaryReader reader(file.payload, path.string());
  for (std::size_t t = 0; t < infos.size(); ++t) {
    reader.ReadArray<float>(infos[t].name, model.parameters.tensors[t]);
  }
  reader.ExpectEnd();
  return model;
}

}  // namespace handpose
