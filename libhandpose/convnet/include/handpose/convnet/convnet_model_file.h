// A trained ConvNet as one file: versioned binary (core/binary_file.h) of kind "convnet". The readable
// metadata line holds the architecture, the preprocessing the inputs need, the training settings and
// the list of parameter tensors; the checksummed payload holds the tensors (float32) in
// DescribeParameters order. docs/formats.md describes it.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "handpose/convnet/network_architecture.h"
#include "handpose/convnet/network_parameters.h"
#include "handpose/convnet/preprocess_options.h"

namespace handpose {

struct ConvNetModel {
  NetworkArchitecture architecture;
  PreprocessOptions preprocessing;
  NetworkParameters<float> parameters;
  // Free-form record of how it was trained (SGD settings, seed, epochs, ...).
  nlohmann::json training = nlohmann::json::object();
};

inline constexpr int kConvNetFileVersion = 1;

void WriteConvNetFile(const std::filesystem::path& path, const ConvNetModel& model);
// Errors name the file: wrong kind or version, truncation, bad checksum, metadata that does not
// match the payload.
ConvNetModel ReadConvNetFile(const std::filesystem::path& path);

}  // namespace handpose
