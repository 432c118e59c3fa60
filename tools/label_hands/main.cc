// label-hands: ground-truth hand masks from RGB-D captures of hands painted red, as the paper made its
// forest's training labels (HSV distance, median filter, graph cut, depth-sensitive flood fill).
//   label-hands --data DIR [--out DIR] [--camera 1] [--reference-color R,G,B] [--hue-tolerance DEG]
//               [--saturation-tolerance S] [--min-value V] [--depth-band MM] [--flood-radius PX]
//               [--report out.json]
// Reads rgb_<k>_<f>.png with depth_<k>_<f>.png of camera k from DIR; writes mask_<k>_<f>.png (8-bit,
// 255 = hand) into --out (default DIR). Frames whose mask exists are kept (resume).
#include <cstdio>
#include <iostream>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/option_checks.h"
#include "common/output_checks.h"
#include "common/run_tool.h"
#include "handpose/core/dataset_layout.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/progress.h"
#include "handpose/forest/label_dataset_from_color.h"

int main(int argc, char** argv) {
  CLI::App app{"Labels painted hands in RGB-D frames: writes the hand masks of a dataset folder.", "label-hands"};
  std::string data, out, report_path;
  int camera = 1;
  handpose::HandLabelOptions options;
  std::vector<int> reference{options.color.reference_rgb[0], options.color.reference_rgb[1], options.color.reference_rgb[2]};
  app.add_option("--data", data, "Dataset folder with rgb_<k>_<f>.png and depth_<k>_<f>.png")->required()->check(CLI::ExistingDirectory);
  app.add_option("--out", out, "Folder for mask_<k>_<f>.png (default: --data)");
  app.add_option("--camera", camera, "Camera k of the file names")
      ->check(handpose::Count(1, handpose::kMaxCamera))
      ->capture_default_str();
  app.add_option("--reference-color", reference, "The paint's colour, R,G,B (0-255)")
      ->delimiter(',')->expected(3)->check(handpose::Count(0, 255))->capture_default_str();
  app.add_option("--hue-tolerance", options.color.hue_tolerance_deg, "Hue difference (degrees) at colour distance 1")
      ->check(handpose::FiniteRange(0, 180, handpose::RangeEnd::kOpen, handpose::RangeEnd::kClosed))
      ->capture_default_str();
  app.add_option("--saturation-tolerance", options.color.saturation_tolerance, "Saturation shortfall at colour distance 1")
      ->check(handpose::FinitePositive())
      ->capture_default_str();
  app.add_option("--min-value", options.color.min_value, "Darker pixels (HSV value, 0-1) are never hand")
      ->check(handpose::FiniteRange(0, 1, handpose::RangeEnd::kClosed, handpose::RangeEnd::kOpen))
      ->capture_default_str();
  app.add_option("--depth-band", options.depth_band_mm, "Pixels farther than this (mm) from the hand's depth are background")
      ->check(handpose::FinitePositive())
      ->capture_default_str();
  app.add_option("--flood-radius", options.flood_radius_px, "Steps the depth flood fill may grow past the graph cut (pixels)")
      ->check(handpose::Count(0, 10000))
      ->capture_default_str();
  app.add_option("--report", report_path, "Write a JSON report (hand pixels per frame)");
  return handpose::RunTool(app, argc, argv, [&] {
    // The masks go into --data by default (mask_<k>_<f>.png, a name no input has): only the report is checked.
    handpose::CheckOutputs({{"--report", report_path}}, {{"--data", data}});
    handpose::CheckOutputFolders({{out.empty() ? "--data" : "--out", out.empty() ? data : out}});
    for (int c = 0; c < 3; ++c) options.color.reference_rgb[c] = static_cast<unsigned char>(reference[static_cast<std::size_t>(c)]);
    const std::filesystem::path out_dir = out.empty() ? std::filesystem::path(data) : std::filesystem::path(out);
    handpose::ProgressPrinter progress("label-hands", std::cerr, handpose::StandardErrorIsTerminal());
    const handpose::ColorLabelReport report = handpose::LabelDatasetFromColor(data, out_dir, camera, options, progress.Callback());
    progress.Finish();
    std::printf("%s: %zu frames of camera %d, %d labelled, %d already labelled (kept)\n", out_dir.c_str(), report.frames.size(), camera,
                report.labelled, report.resumed);
    if (!report_path.empty()) {
      nlohmann::json frames = nlohmann::json::array();
      for (const handpose::ColorLabelFrame& frame : report.frames) {
        frames.push_back({{"frame", frame.frame},
                          {"mask", handpose::DatasetFrameFileName(handpose::FrameKind::kMask, camera, frame.frame)},
                          {"hand_pixels", frame.hand_pixels},
                          {"resumed", frame.resumed}});
      }
      const nlohmann::json json = {{"data", data}, {"out", out_dir.string()}, {"camera", camera},
                                   {"reference_color", reference}, {"frames", report.frames.size()},
                                   {"labelled", report.labelled}, {"resumed", report.resumed}, {"per_frame", frames}};
      handpose::WriteFileAtomically(report_path, json.dump(2) + "\n");
    }
  });
}
