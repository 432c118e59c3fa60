#include "handpose/track/depth_directory_source.h"

#include <algorithm>
#include <cstdio>

#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

// The camera and frame of an NYU-layout depth file name, or false for any other name.
bool ParseNyuDepthName(const std::string& name, int* camera, int* frame) {
  char tail = 0;
  return std::sscanf(name.c_str(), "depth_%d_%d.pn%c", camera, frame, &tail) == 3 && tail == 'g' && *camera >= 1 &&
         *frame >= 1 && name == DatasetFrameFileName(FrameKind::kDepth, *camera, *frame);
}

}  // namespace

void DepthDirectoryOptions::Check() const {
  CheckInput(nyu_camera >= 1 && nyu_camera <= 3, "DepthDirectoryOptions", "nyu_camera must be 1, 2 or 3");
  CheckInput(first >= 1, "DepthDirectoryOptions", "first must be >= 1");
  CheckInput(count == -1 || count >= 1, "DepthDirectoryOptions", "count must be -1 (all) or >= 1");
}

DepthDirectorySource::DepthDirectorySource(std::filesystem::path directory, CameraIntrinsics camera,
                                           const DepthDirectoryOptions& options)
    : directory_(std::move(directory)), camera_(camera) {
  options.Check();
  camera_.Check();
  std::error_code ec;
  if (std::filesystem::is_regular_file(directory_, ec) && directory_.extension() == ".png") {
    // One depth PNG: a stream of one frame, numbered as its NYU name says (else 1).
    int camera_number = 0;
    int frame = 0;
    nyu_layout_ = ParseNyuDepthName(directory_.filename().string(), &camera_number, &frame);
    files_.push_back({directory_, nyu_layout_ ? frame : 1});
  } else if (std::filesystem::is_directory(directory_, ec)) {
    ListFolder(options);
  } else {
    ThrowFileError(directory_, std::filesystem::exists(directory_, ec) ? "is neither a folder of depth frames nor a depth PNG"
                                                                       : "no such folder of depth frames or depth PNG");
  }
  const std::size_t first = static_cast<std::size_t>(options.first - 1);
  if (first >= files_.size()) {
    ThrowFileError(directory_, "holds " + std::to_string(files_.size()) + " frames, fewer than the first one asked for (" +
                                   std::to_string(options.first) + ")");
  }
  files_.erase(files_.begin(), files_.begin() + static_cast<std::ptrdiff_t>(first));
  if (options.count > 0 && files_.size() > static_cast<std::size_t>(options.count)) {
    files_.resize(static_cast<std::size_t>(options.count));
  }
}

void DepthDirectorySource::ListFolder(const DepthDirectoryOptions& options) {
  std::error_code ec;
  std::vector<FrameFile> nyu;
  std::vector<std::filesystem::path> plain;
  for (const auto& entry : std::filesystem::directory_iterator(directory_)) {
    if (!entry.is_regular_file(ec)) continue;
    const std::string name = entry.path().filename().string();
    int camera_number = 0;
    int frame = 0;
    if (ParseNyuDepthName(name, &camera_number, &frame)) {
      if (camera_number == options.nyu_camera) nyu.push_back({entry.path(), frame});
    } else if (entry.path().extension() == ".png" && name.rfind("depth", 0) == 0) {
      plain.push_back(entry.path());
    }
  }
  // NYU directories also hold rgb_, synthdepth_ and mask_ PNGs: only depth_ files are frames. A plain
  // directory's frames are its PNGs whose names start with "depth", or else all of its PNGs.
  if (plain.empty() && nyu.empty()) {
    for (const auto& entry : std::filesystem::directory_iterator(directory_)) {
      if (entry.is_regular_file(ec) && entry.path().extension() == ".png") plain.push_back(entry.path());
    }
  }
  nyu_layout_ = !nyu.empty();
  if (nyu_layout_) {
    std::sort(nyu.begin(), nyu.end(), [](const FrameFile& a, const FrameFile& b) { return a.number < b.number; });
    files_ = std::move(nyu);
  } else {
    std::sort(plain.begin(), plain.end());
    for (std::size_t i = 0; i < plain.size(); ++i) files_.push_back({plain[i], static_cast<int>(i) + 1});
  }
  if (files_.empty()) {
    ThrowFileError(directory_, "holds no depth frames (depth_<camera>_<frame>.png or *.png)");
  }
}

std::optional<DepthFrame> DepthDirectorySource::Next() {
  if (next_ >= files_.size()) return std::nullopt;
  const FrameFile& file = files_[next_++];
  DepthFrame frame;
  frame.number = file.number;
  frame.name = file.path.filename().string();
  try {
    frame.depth = ReadDepthPng(file.path, camera_);
  } catch (const Error& error) {
    frame.error = error.what();
    frame.depth.release();
  }
  return frame;
}

}  // namespace handpose
