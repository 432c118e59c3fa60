// One split (train/ or test/) of a dataset directory in the NYU layout (dataset_layout.h): the frames
// present, their depth and colour images, and the keypoints of joint_data.mat when it is there.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "handpose/core/camera.h"
#include "handpose/core/dataset_layout.h"
#include "handpose/core/nyu_mat_files.h"

namespace handpose {

class NyuDataset {
 public:
  // Scans directory for depth_<camera>_<frame>.png files and reads joint_data.mat if present. camera is
  // the intrinsics of every camera of the rig (NYU's three share them). Throws Error if the folder is
  // missing or holds no depth frames and no joint_data.mat.
  explicit NyuDataset(std::filesystem::path directory, CameraIntrinsics camera);

  const std::filesystem::path& directory() const { return directory_; }
  // Number of cameras (1-3) and the frame numbers present for camera 1, ascending.
  int camera_count() const { return camera_count_; }
  const std::vector<int>& frames() const { return frames_; }
  // Whether joint_data.mat was found, and its content.
  bool has_joints() const { return joints_.has_value(); }
  const NyuJointData& joints() const;

  std::filesystem::path FramePath(FrameKind kind, int camera, int frame) const;
  // Depth in millimetres (CV_16UC1), checked against the camera.
  cv::Mat ReadDepth(int camera, int frame) const;
  cv::Mat ReadSynthDepth(int camera, int frame) const;
  // Colour, CV_8UC3 BGR.
  cv::Mat ReadRgb(int camera, int frame) const;

 private:
  std::filesystem::path directory_;
  CameraIntrinsics camera_;
  int camera_count_ = 0;
  std::vector<int> frames_;
  std::optional<NyuJointData> joints_;
};

// Reads a frame list such as nyu_test_list_0001-2000.txt: one relative path a line.
std::vector<std::string> ReadFrameList(const std::filesystem::path& path);

}  // namespace handpose
