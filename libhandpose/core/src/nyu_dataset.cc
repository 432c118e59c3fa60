#include "handpose/core/nyu_dataset.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <sstream>

#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"

namespace handpose {

NyuDataset::NyuDataset(std::filesystem::path directory, CameraIntrinsics camera)
    : directory_(std::move(directory)), camera_(camera) {
  camera_.Check();
  std::error_code ec;
  if (!std::filesystem::is_directory(directory_, ec)) ThrowFileError(directory_, "no such dataset folder");
  for (const auto& entry : std::filesystem::directory_iterator(directory_)) {
    int camera_number = 0;
    int frame = 0;
    char tail = 0;
    const std::string name = entry.path().filename().string();
    if (std::sscanf(name.c_str(), "depth_%d_%d.pn%c", &camera_number, &frame, &tail) == 3 && tail == 'g' &&
        camera_number >= 1 && frame >= 1 && name == DatasetFrameFileName(FrameKind::kDepth, camera_number, frame)) {
      camera_count_ = std::max(camera_count_, camera_number);
      if (camera_number == 1) frames_.push_back(frame);
    }
  }
  std::sort(frames_.begin(), frames_.end());
  const std::filesystem::path joint_file = directory_ / kJointDataFileName;
  if (std::filesystem::exists(joint_file, ec)) {
    joints_ = ReadNyuJointData(joint_file);
    camera_count_ = std::max(camera_count_, static_cast<int>(joints_->joint_uvd.size()));
  }
  if (frames_.empty() && !joints_) {
    ThrowFileError(directory_, "holds neither depth_<camera>_<frame>.png frames nor joint_data.mat");
  }
}

const NyuJointData& NyuDataset::joints() const {
  if (!joints_) ThrowFileError(directory_ / kJointDataFileName, "no such file: the dataset has no keypoints");
  return *joints_;
}

std::filesystem::path NyuDataset::FramePath(FrameKind kind, int camera, int frame) const {
  return directory_ / DatasetFrameFileName(kind, camera, frame);
}

cv::Mat NyuDataset::ReadDepth(int camera, int frame) const {
  return ReadDepthPng(FramePath(FrameKind::kDepth, camera, frame), camera_);
}

cv::Mat NyuDataset::ReadSynthDepth(int camera, int frame) const {
  return ReadDepthPng(FramePath(FrameKind::kSynthDepth, camera, frame), camera_);
}

cv::Mat NyuDataset::ReadRgb(int camera, int frame) const {
  return ReadColorPng(FramePath(FrameKind::kRgb, camera, frame));
}

std::vector<std::string> ReadFrameList(const std::filesystem::path& path) {
  std::istringstream text(ReadFileText(path));
  std::vector<std::string> frames;
  std::string line;
  while (std::getline(text, line)) {
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    if (!line.empty()) frames.push_back(line);
  }
  if (frames.empty()) ThrowFileError(path, "lists no frames");
  return frames;
}

}  // namespace handpose
