#include "handpose/forest/label_dataset_from_color.h"

#include <algorithm>
#include <cctype>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/png_io.h"

namespace handpose {
namespace {

// Frame numbers of the rgb_<camera>_<7 digits>.png files in the folder, ascending.
std::vector<int> ColorFrames(const std::filesystem::path& data, int camera) {
  std::error_code ec;
  if (!std::filesystem::is_directory(data, ec)) ThrowFileError(data, "not a folder");
  const std::string prefix = "rgb_" + std::to_string(camera) + "_";
  std::vector<int> frames;
  for (const auto& entry : std::filesystem::directory_iterator(data, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() != prefix.size() + 11 || name.compare(0, prefix.size(), prefix) != 0 || entry.path().extension() != ".png") continue;
    const std::string digits = name.substr(prefix.size(), 7);
    if (!std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); })) continue;
    const int frame = std::stoi(digits);
    if (frame >= 1 && name == DatasetFrameFileName(FrameKind::kRgb, camera, frame)) frames.push_back(frame);
  }
  if (ec) ThrowFileError(data, "cannot list the folder: " + ec.message());
  std::sort(frames.begin(), frames.end());
  return frames;
}

}  // namespace

ColorLabelReport LabelDatasetFromColor(const std::filesystem::path& data, const std::filesystem::path& out, int camera,
                                       const HandLabelOptions& options, const ProgressCallback& progress) {
  options.Check();
  CheckInput(camera >= 1, "LabelDatasetFromColor", "cameras are numbered from 1");
  const std::vector<int> frames = ColorFrames(data, camera);
  if (frames.empty()) ThrowFileError(data, "holds no colour frames of camera " + std::to_string(camera) + " (rgb_" + std::to_string(camera) + "_<frame>.png)");
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) ThrowFileError(out, "cannot create the output folder: " + ec.message());

  ColorLabelReport report;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const int f = frames[i];
    const std::filesystem::path mask_path = out / DatasetFrameFileName(FrameKind::kMask, camera, f);
    ColorLabelFrame result{f, 0, false};
    if (std::filesystem::exists(mask_path, ec)) {
      const cv::Mat mask = ReadPng(mask_path);
      if (mask.type() != CV_8UC1) ThrowFileError(mask_path, "an existing mask must be 8-bit grey");
      result.hand_pixels = cv::countNonZero(mask);
      result.resumed = true;
      ++report.resumed;
    } else {
      const std::filesystem::path rgb_path = data / DatasetFrameFileName(FrameKind::kRgb, camera, f);
      const std::filesystem::path depth_path = data / DatasetFrameFileName(FrameKind::kDepth, camera, f);
      if (!std::filesystem::exists(depth_path, ec)) ThrowFileError(depth_path, "missing (the depth frame of " + rgb_path.filename().string() + ")");
      const cv::Mat depth = ReadDepthPng(depth_path);
      cv::Mat rgb;
      cv::cvtColor(ReadColorPng(rgb_path), rgb, cv::COLOR_BGR2RGB);
      if (rgb.size() != depth.size()) {
        ThrowFileError(rgb_path, std::to_string(rgb.cols) + "x" + std::to_string(rgb.rows) + " but its depth frame is " +
                                     std::to_string(depth.cols) + "x" + std::to_string(depth.rows));
      }
      const cv::Mat mask = LabelHandFromColor(rgb, depth, options);
      WritePng(mask_path, mask);
      result.hand_pixels = cv::countNonZero(mask);
      ++report.labelled;
    }
    report.frames.push_back(result);
    if (progress) progress(static_cast<std::int64_t>(i + 1), static_cast<std::int64_t>(frames.size()));
  }
  return report;
}

}  // namespace handpose
