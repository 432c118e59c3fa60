#include "handpose/forest/segmentation_dataset.h"

#include <algorithm>
#include <cstdio>

#include <opencv2/core.hpp>

#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_image.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/png_io.h"

namespace handpose {

std::vector<SegmentationFrameFiles> ListSegmentationDataset(const std::filesystem::path& directory) {
  std::error_code ec;
  if (!std::filesystem::is_directory(directory, ec)) ThrowFileError(directory, "no such dataset folder");
  std::vector<std::pair<std::pair<int, int>, std::filesystem::path>> masks;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    int camera = 0, frame = 0;
    char tail = 0;
    const std::string name = entry.path().filename().string();
    if (std::sscanf(name.c_str(), "mask_%d_%d.pn%c", &camera, &frame, &tail) == 3 && tail == 'g' && camera >= 1 &&
        frame >= 1 && name == DatasetFrameFileName(FrameKind::kMask, camera, frame)) {
      masks.push_back({{camera, frame}, entry.path()});
    }
  }
  std::sort(masks.begin(), masks.end());
  if (masks.empty()) ThrowFileError(directory, "holds no mask_<camera>_<frame>.png files (a synth dataset is needed)");
  std::vector<SegmentationFrameFiles> files;
  for (const auto& [key, mask_path] : masks) {
    files.push_back({directory / DatasetFrameFileName(FrameKind::kDepth, key.first, key.second), mask_path});
  }
  return files;
}

ForestTrainingImage LoadSegmentationFrame(const SegmentationFrameFiles& files, double depth_unit_mm) {
  ForestTrainingImage image;
  image.depth = ConvertDepthUnitsToMillimetres(ReadDepthPng(files.depth), depth_unit_mm);
  image.mask = ReadPng(files.mask);
  if (image.mask.type() != CV_8UC1) ThrowFileError(files.mask, "must be an 8-bit grey PNG");
  if (image.mask.size() != image.depth.size()) {
    ThrowFileError(files.depth, "is " + std::to_string(image.depth.cols) + "x" + std::to_string(image.depth.rows) + " but its mask " +
                                    files.mask.filename().string() + " is " + std::to_string(image.mask.cols) + "x" +
                                    std::to_string(image.mask.rows));
  }
  return image;
}

std::vector<ForestTrainingImage> LoadSegmentationDataset(const std::filesystem::path& directory, double depth_unit_mm) {
  std::vector<ForestTrainingImage> images;
  for (const SegmentationFrameFiles& files : ListSegmentationDataset(directory)) {
    images.push_back(LoadSegmentationFrame(files, depth_unit_mm));
  }
  return images;
}

double SegmentationErrors::FalsePositiveShare() const {
  const double wrong = false_positives + false_negatives;
  return wrong > 0 ? false_positives / wrong : 0;
}

double SegmentationErrors::FalseNegativeShare() const {
  const double wrong = false_positives + false_negatives;
  return wrong > 0 ? false_negatives / wrong : 0;
}

void SegmentationErrors::Add(const SegmentationErrors& other) {
  hand_pixels += other.hand_pixels;
  false_positives += other.false_positives;
  false_negatives += other.false_negatives;
}

SegmentationErrors CompareMasks(const cv::Mat& predicted, const cv::Mat& truth, const cv::Mat& depth) {
  CheckDepthImage(depth, "CompareMasks");
  CheckInput(predicted.type() == CV_8UC1 && truth.type() == CV_8UC1 && predicted.size() == depth.size() &&
                 truth.size() == depth.size(),
             "CompareMasks", "masks must be CV_8UC1 of the depth's size");
  const cv::Mat valid = depth > 0;
  const cv::Mat is_hand = (truth > 0) & valid, said_hand = (predicted > 0) & valid;
  SegmentationErrors errors;
  errors.hand_pixels = cv::countNonZero(is_hand);
  errors.false_positives = cv::countNonZero(said_hand & ~is_hand);
  errors.false_negatives = cv::countNonZero(is_hand & ~said_hand);
  return errors;
}

}  // namespace handpose
