// A trained ConvNet as one file: versioned binary (core/binary_file.h) of kind "convnet". The readable
// metadata line holds the architecture, the preprocessing the inputs need, the training settings and
// the list of parameter tensors; the checksummed payload holds the tensors in DescribeParameters order.
// Version 1 stores every tensor as float32 (training's output, exact). Version 2 stores the fully
// connected layers' weights as int8 with one float32 scale per row (int8_rows.h) and the rest as
// float32: a quarter of the bytes, which is how the shipped network fits in data/models/, and exactly
// what int8 inference uses, so a version 2 file tracks as its float32 source does with --fc-precision
// int8. docs/formats.md describes both.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "handpose/convnet/network_architecture.h"
#include "handpose/convnet/network_parameters.h"
#include "handpose/convnet/preprocess_options.h"
#include "handpose/convnet/weight_precision.h"

namespace handpose {

struct ConvNetModel {
  NetworkArchitecture architecture;
  PreprocessOptions preprocessing;
  // Always float32 in memory: a file's int8 weights are read back dequantized (scale x value).
  NetworkParameters<float> parameters;
  // Free-form record of how it was trained (SGD settings, seed, epochs, ...).
  nlohmann::json training = nlohmann::json::object();
  // How the file this model was read from stored the fully connected weights (kFloat32 or kInt8).
  WeightPrecision stored_fc_precision = WeightPrecision::kFloat32;
};

// The newest version this build reads and writes.
inline constexpr int kConvNetFileVersion = 2;

// fc_storage: kFloat32 writes version 1, kInt8 version 2 (kBfloat16 is an error). Atomic.
void WriteConvNetFile(const std::filesystem::path& path, const ConvNetModel& model,
                      WeightPrecision fc_storage = WeightPrecision::kFloat32);
// Errors name the file: wrong kind or version, truncation, bad checksum, metadata that does not
// match the payload.
ConvNetModel ReadConvNetFile(const std::filesystem::path& path);

}  // namespace handpose
