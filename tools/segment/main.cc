// segment: hand masks of depth frames with a trained forest (and, on request, P(hand) maps).
//   segment --input DIR|FILE --out DIR [--forest forest.bin] [--camera nyu|sr305|FILE] [--stride 1]
//           [forest flags: --early-exit-trees --refine-boundaries --refine-stride ...]
//           [clean-up flags: --threshold --median --flood-threshold --flood-step --flood-max-steps]
//           [--probability]
// Without --forest the shipped forest (core/find_model_file.h). Reads every *.png depth frame (16-bit grey or NYU packed) of DIR; writes <name>_mask.png (255 =
// hand) and, with --probability, <name>_probability.png (16-bit, 65535 = 1).
#include <algorithm>
#include <cstdio>
#include <iostream>

#include <opencv2/core.hpp>

#include "common/forest_options.h"
#include "common/output_checks.h"
#include "common/run_tool.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/find_model_file.h"
#include "handpose/core/png_io.h"
#include "handpose/forest/clean_hand_mask.h"
#include "handpose/forest/decision_forest.h"

int main(int argc, char** argv) {
  CLI::App app{"Segments the hand in depth frames with a trained forest.", "segment"};
  std::string forest_path, input, out, camera_name = "nyu";
  handpose::ForestInferenceOptions inference;
  bool write_probability = false;
  app.add_option("--forest", forest_path, "Forest file (default: the shipped forest.bin)")->check(CLI::ExistingFile);
  app.add_option("--input", input, "A depth PNG or a folder of them")->required()->check(CLI::ExistingPath);
  app.add_option("--out", out, "Output folder")->required();
  app.add_option("--camera", camera_name, "Camera preset or file (its depth unit; the forest's offsets are scaled to its focal length)")->capture_default_str();
  handpose::HandMaskOptions mask_options;
  handpose::AddForestInferenceOptions(app, inference);
  handpose::AddHandMaskOptions(app, mask_options);
  app.add_flag("--probability", write_probability, "Also write the P(hand) maps");
  return handpose::RunTool(app, argc, argv, [&] {
    // --out may be the input folder: the masks are <stem>_mask.png, which segment never reads as depth.
    // It may not be an input file (nor lie in one's place).
    std::vector<handpose::FlagPath> inputs = {{"--forest", forest_path}, {"--camera", camera_name}};
    if (!std::filesystem::is_directory(input)) inputs.push_back({"--input", input});
    handpose::CheckOutputsAreNotInputs({{"--out", out}}, inputs);
    handpose::CheckOutputFolders({{"--out", out}});
    const handpose::DecisionForest forest =
        handpose::ReadForestFile(handpose::FindModelFile(handpose::kDefaultForestFile, "forest", forest_path));
    const handpose::Camera camera = handpose::LoadCamera(camera_name);
    if (app.count("--offset-scale") == 0) inference.offset_scale = handpose::ForestOffsetScale(camera.intrinsics);
    std::vector<std::filesystem::path> frames;
    if (std::filesystem::is_directory(input)) {
      for (const auto& entry : std::filesystem::directory_iterator(input)) {
        const std::string name = entry.path().filename().string();
        if (entry.path().extension() == ".png" && name.find("mask") == std::string::npos && name.find("rgb") == std::string::npos) {
          frames.push_back(entry.path());
        }
      }
      std::sort(frames.begin(), frames.end());
    } else {
      frames.push_back(input);
    }
    if (frames.empty()) throw handpose::Error(input + ": holds no depth PNGs");
    for (const std::filesystem::path& frame : frames) {
      const cv::Mat depth = handpose::ReadDepthPng(frame, camera.intrinsics);
      const cv::Mat probability = forest.HandProbability(depth, inference);
      const cv::Mat mask = handpose::CleanHandMask(probability, depth, mask_options);
      const std::filesystem::path stem = std::filesystem::path(out) / frame.stem();
      handpose::WritePng(stem.string() + "_mask.png", mask);
      if (write_probability) {
        cv::Mat scaled;
        probability.convertTo(scaled, CV_16U, 65535.0);
        handpose::WritePng(stem.string() + "_probability.png", scaled);
      }
      std::printf("%s: %d hand pixels\n", frame.filename().c_str(), cv::countNonZero(mask));
    }
  });
}
