// convert-convnet: rewrites a ConvNet model file with its fully connected weights stored another way.
//   convert-convnet --in trained.bin --out shipped.bin [--fc-precision int8|fp32]
// int8 (the default) keeps one scale per row, a quarter of the bytes (docs/formats.md, "ConvNet model
// file"); the tracker's int8 inference reads the same weights. The metadata is kept, with
// training.converted_from naming the input.
#include <cstdio>

#include "common/output_checks.h"
#include "common/run_tool.h"
#include "handpose/convnet/convnet_model_file.h"
#include "handpose/convnet/weight_precision.h"

int main(int argc, char** argv) {
  CLI::App app{"Rewrites a ConvNet model file with int8 (or fp32) fully connected weights.", "convert-convnet"};
  std::string in, out, precision = "int8";
  app.add_option("--in", in, "ConvNet model file (train-convnet --out)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out, "Model file to write")->required();
  app.add_option("--fc-precision", precision, "Storage of the fully connected weights: int8 or fp32")->capture_default_str();
  return handpose::RunTool(app, argc, argv, [&] {
    // Converting in place would be read first and written atomically, but the conversion loses
    // precision (int8) for good, and a failed write must leave the model as it was: refused.
    handpose::CheckOutputs({{"--out", out}}, {{"--in", in}});
    const handpose::WeightPrecision storage = handpose::ParseWeightPrecision(precision);
    handpose::ConvNetModel model = handpose::ReadConvNetFile(in);
    model.training["converted_from"] = std::filesystem::path(in).filename().string();
    handpose::WriteConvNetFile(out, model, storage);
    std::printf("convert-convnet: %s -> %s (fully connected weights %s, %.1f MB)\n", in.c_str(), out.c_str(),
                precision.c_str(), static_cast<double>(std::filesystem::file_size(out)) / 1e6);
  });
}
