// Depth frames from a directory, in file-name order. Two layouts are recognised: an NYU dataset
// directory (depth_<camera>_<frame:07d>.png, dataset_layout.h), from which one camera's frames are
// taken and numbered as the dataset numbers them; and any other directory of depth PNGs (*.png, 16-bit
// grey or NYU's packed RGB, told apart per file), numbered 1, 2, ... in name order. A single depth PNG
// is a stream of one frame.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "handpose/core/camera.h"
#include "handpose/track/depth_frame_source.h"

namespace handpose {

struct DepthDirectoryOptions {
  // Camera of an NYU dataset directory whose frames are read (1-3); ignored for plain directories.
  int nyu_camera = 1;
  // First frame (1-based position in the stream) and how many to read (-1: all).
  int first = 1;
  int count = -1;

  void Check() const;
};

class DepthDirectorySource : public DepthFrameSource {
 public:
  // Lists the frames of directory (a folder, or one .png); throws Error naming it when it is missing
  // or holds no depth PNG.
  DepthDirectorySource(std::filesystem::path directory, CameraIntrinsics camera,
                       const DepthDirectoryOptions& options = {});

  std::optional<DepthFrame> Next() override;
  int FrameCount() const override { return static_cast<int>(files_.size()); }

  // Whether the directory was recognised as an NYU dataset.
  bool is_nyu_dataset() const { return nyu_layout_; }

 private:
  // The frames of a folder, in either layout.
  void ListFolder(const DepthDirectoryOptions& options);

  struct FrameFile {
    std::filesystem::path path;
    int number = 0;
  };
  std::filesystem::path directory_;
  CameraIntrinsics camera_;
  bool nyu_layout_ = false;
  std::vector<FrameFile> files_;
  std::size_t next_ = 0;
};

}  // namespace handpose
